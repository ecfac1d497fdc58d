"""scripts/figures.py's figure families, one module each (common: shared helpers)."""
