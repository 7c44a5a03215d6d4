"""The walk-through's text of one step, for the chosen method: least squares and the
conventional transfer in their own modules, modes 1 and 2 in :mod:`.walk_eigen`.

Every number is the solver's, gathered by :func:`explorer.scenario.walk.walk_of`.
"""

from __future__ import annotations

from ..scenario.params import Method
from ..scenario.tour import TITLES
from ..scenario.walk import Walk
from . import walk_eigen, walk_lsq, walk_transfer


def walk_markdown(walk: Walk) -> str:
    """Step ``walk.index`` (0-based) of the chosen method's walk-through, with its numbers."""
    method = walk.view.params.method
    head = f"**Step {walk.index + 1} of {len(walk.steps)}, {TITLES[method]}.** "
    if walk.refusal is not None:
        return head + f"The {TITLES[method]} refuses this scenario ({walk.refusal}); fix it first."
    if method is Method.LSQ:
        return walk_lsq.markdown(walk, head)
    if method is Method.CONVENTIONAL:
        return walk_transfer.markdown(walk, head)
    return walk_eigen.markdown(walk)
