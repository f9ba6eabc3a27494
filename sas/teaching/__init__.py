"""Teaching by demonstration (paper Sec. III): MVNX and event input, the shipped synthetic
teacher, retargeting (Eq. 1), online segmentation by arm managers, attentional binding of
segments to subtasks, and the learned LTM writer."""
