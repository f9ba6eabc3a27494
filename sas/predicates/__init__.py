"""Facts declared, not hard-coded: a library of predicates over a physical state
(:mod:`sas.predicates.library`, :mod:`sas.predicates.state`), the bindings of a scene's fact
shapes to them (:mod:`sas.predicates.binding`: ``{A}.{O}.taken`` is ``held(arm={A},
object={O})``) and the monitor that evaluates them over time (:mod:`sas.predicates.monitor`).

The same library is evaluated by every world that has a physical state (the MuJoCo kitchen on
its physics, the teaching world on the demonstrated hand and the objects it moves), so that a
task's facts mean the same thing wherever they are read. This package module imports nothing:
the checker reads fact shapes (:mod:`sas.predicates.template`) without numpy.
"""
