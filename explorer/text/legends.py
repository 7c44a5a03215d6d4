"""The panel's texts that no scenario changes: the app's name, the introductions, the
legends and the glossary."""

from __future__ import annotations

APP_NAME = "IMU alignment explorer"


INTRO = (
    "**Why the 1969 eigen vector method exists.** The conventional transfer copies the CSM's "
    "platform alignment to the docked LM through the nominal docking geometry, so it is off by "
    "the real misalignment of the two navigation bases. The eigen vector method reads both "
    "IMUs at two or three attitudes and does not depend on the docking. Compare the residuals "
    "below, then open **Walk through the method**."
)


LEGEND = "\n".join(
    [
        "- **CSM platform**, **LM platform**: triads X red, Y green, Z blue at each IMU, "
        "turned as the stable members are in inertial space",
        "- **desired** (black dashed triad): where the LM platform should end up",
        "- **eigen result** (teal triad): where the eigen vector solution torques the LM platform",
        "- **conventional result** (pink triad): where the conventional transfer torques it",
        "- **RV1** violet, **RV2** orange: the eigen axes through the stack as the CSM "
        "measures them (thick) and as the LM does (thin, pale); they coincide unless the "
        "tunnel flexes",
        "- **CSM**: white cone and grey cylinder; **LM**: gold descent stage, tunnel at the "
        "docking interface. +Z is up; the grid is 2 m",
        "- *errors drawn xN*: the result triads and the LM's eigen axes are turned N times "
        "further from where they should be than they really are (View > Error exaggeration), "
        "so that arcminutes become visible; a turn is never drawn past 60 deg, and the caption "
        "beside the LM names any factor that cap lowers; the numbers are never exaggerated",
    ]
)


GLOSSARY = "\n".join(
    [
        "- **OT, IN, MI**: the outer, inner and middle gimbals; the torquing angles X (OT), "
        "Y (IN), Z (MI) turn the platform about its gyro axes, Y first, then Z, then X",
        "- **IGA, MGA, OGA**: inner, middle, outer gimbal angle, as the CDUs read them",
        "- **CDU**: coupling data unit, which reads a gimbal angle in counts of 2^-15 "
        "revolution (39.55 arcsec)",
        "- **NB**: navigation base, the mount of the IMU (and optics) on each vehicle",
        "- **REFSMMAT**: the matrix from inertial to stable-member (platform) coordinates",
        "- **SMNB**: the matrix from stable member to navigation base, built from the three "
        "gimbal angles (eq 1)",
        "- **RV1, RV2**: eigen axes, the axes of the stack's rotations from attitude 1 to 2 and 2 "
        "to 3, each measured in both platforms",
        "- **phi**: how far the stack turns between two attitudes; **theta**: the angle between "
        "RV1 and RV2 (mode 2: between RV1 and the docked X axis)",
        "- **Mode 1** uses three attitudes; **mode 2** two, and the docked X axis (the LM's +X "
        "antiparallel to the CSM's) as the second axis",
    ]
)


STARS_INTRO = (
    "**Two-star fine alignment (Shuttle, 1972).** The crew sights two stars; each sighting "
    "gives a star's direction in the *present* platform's coordinates, the catalogue gives it "
    "in inertial space. Two directions fix the platform: the method builds a frame from each "
    "pair (like the eigen frames of the docked method) and torques the platform onto the "
    "*desired* one. The star angle difference (sighted vs catalogue) checks the sightings."
)


STARS_LEGEND = "\n".join(
    [
        "- **sky**: the 37 catalogue stars as named points on a celestial sphere around the "
        "platform (+Z is the celestial north pole, the circles the equator and two meridians)",
        "- **gold**: the two stars entered; **red**: the star really sighted when one is "
        "misidentified",
        "- **catalogue** line of sight: deep blue, to each entered star",
        "- **as sighted**: orange, the sighting read as if the platform were where it should "
        "be, so it misses its star by the platform error; *Torque* turns it with the platform",
        "- **present platform**: triad X red, Y green, Z blue (before, or after *Torque*, as "
        "the readout says); **desired platform**: black triad",
        "- *errors drawn xN* (the caption in the sky): the present platform's error and the "
        "sightings' are drawn N times larger, as in the docked tab (View > Error "
        "exaggeration); the numbers are never exaggerated",
    ]
)


WALK_IDLE = (
    "The 1969 procedure step by step, with this scenario's numbers and the note's equation "
    "numbers. Press **Next** to start."
)
