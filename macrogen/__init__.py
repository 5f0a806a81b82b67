"""macrogen: macro actions for clingo planning encodings.

Parse an action encoding into schemas, compose action sequences into macros with the
published formulas, emit the macro encoding, check it against its base, plan and benchmark.
"""

__version__ = "0.1.0"
