"""A browser view of the executive: live for a run (``sas run --serve``), exact replay for a
trace (``sas serve``). Needs the ``web`` extra (aiohttp); nothing here imports MuJoCo."""
