"""Experiments: trials as pure functions of (config, seed), Table I, local and Ray backends.

Experiments are found by name in :mod:`sas.experiment.registry` (``sas experiment NAME``).
"""
