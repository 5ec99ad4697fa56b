"""sclint: a static analyzer for Boost.Statechart state machines."""

__version__ = "0.1.0"
