"""The working memory: an annotated tree of tasks and behaviours rooted at ``alive``."""

from sas.wm.alive import Alive, RunOutcome
from sas.wm.node import NodeInfo, NodeKind, NodeState
from sas.wm.tree import ROOT, WorkingMemory

__all__ = ["ROOT", "Alive", "NodeInfo", "NodeKind", "NodeState", "RunOutcome", "WorkingMemory"]
