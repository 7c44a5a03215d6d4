"""Floor 4: the server: the app and its tabs, the hardening (origin check, limits, hosts),
the page script, and the offline lesson."""
