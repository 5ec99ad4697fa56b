"""sclint: a static analyzer for Boost.Statechart state machines."""

__version__ = "0.1.0"


class UserError(Exception):
    """Something the person running sclint can mend (a bad option, configuration, database,
    baseline or revision), said in its one sentence: the command line prints it and exits 2.
    Defined here, where every module's errors can derive from it, so that the command line
    catches them all without importing the modules that raise them."""
