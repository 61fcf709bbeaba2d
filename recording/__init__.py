"""Recording: writing what a run produced — files that are never half-written
(``files``) and Rerun recordings (``rerun``). Sits above ``walkers`` and below ``coupling``
and ``scenarios``: both the environment and the scenario runner record through it."""
