"""Floor 3: one browser tab: its panel and controls, its state, its worker thread and what
the worker does for each request (:class:`~.session.Session` wires them)."""
