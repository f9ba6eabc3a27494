"""The schema language: grammar loading, parser, AST with positions, printer, syntax errors."""
