"""Teaching by demonstration (paper Sec. III): MVNX and event input, the shipped synthetic
teacher, retargeting (Eq. 1), online segmentation by arm managers, attentional binding of
segments to subtasks, and the learned LTM writer."""

#: The synthetic teacher's seed that teaches the pizza by default (``sas demo``, ``sas
#: experiment``); why 2, and Table I over teacher seeds 0-4: docs/execution.md.
TEACH_SEED = 2
