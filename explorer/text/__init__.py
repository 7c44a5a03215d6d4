"""Floor 2: every sentence, table, plot and picture the panel shows, as pure functions of
the scenario's views (:mod:`explorer.scenario`); no solver calls, no viser."""
