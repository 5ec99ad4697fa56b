"""What the tests add to the CMake door project of fixtures/projects/door."""

from __future__ import annotations

#: A state nothing enters, for the header both of the project's sources include.
UNREACHABLE_IN_HEADER = """
namespace door
{
  struct Jammed : sc::simple_state< Jammed, Door >
  {
    typedef sc::transition< EvOpen, Open > reactions;
  };
}
"""
