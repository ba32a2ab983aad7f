"""The procedural part catalog: geometry specs, furniture generators, catalog I/O, loading into ManiSkill."""
