"""Floor 1, the ground: a scenario and everything computed from it, no viser.

The parameters (:mod:`.params`), the presets, the flown readings (package data), and every
solver call the explorer makes: :mod:`.docked` and :mod:`.measured` turn a scenario into a
frozen :class:`~.view.DockedView`, :mod:`.prediction` adds what is shown at rest, and the
two-star tab, the walk-through's numbers, the plan and its study have their own modules.
"""
