"""Equal-effort tuning of the three joint laws (``exocosim tune``) and the held-out comparison
(``exocosim compare --heldout``).

:mod:`.scenarios` (training and held-out sets), :mod:`.space` (search space),
:mod:`.cost` (the one cost), :mod:`.setup` (input checks before any walk), :mod:`.study`
(Optuna study, walks on Dask), :mod:`.report` (``tuned.toml``, ``tune.csv``, plots),
:mod:`.heldout` (held-out walks, statistics, Wilcoxon test).
"""
