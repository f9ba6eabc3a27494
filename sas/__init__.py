"""sas: imitation learning and attentional supervision of dual-arm structured tasks."""

__version__ = "0.1.0"
