"""The ``sas`` command line: a thin layer over the packages, one module per sub-command."""
