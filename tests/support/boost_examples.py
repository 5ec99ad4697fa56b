"""The programs of the Boost.Statechart examples Debian ships (libboost1.74-doc): each
name, with its translation units relative to paths.BOOST_EXAMPLES."""

from __future__ import annotations

PROGRAMS = {
    "Camera": ["Camera/Camera.cpp", "Camera/Configuring.cpp", "Camera/Main.cpp", "Camera/Shooting.cpp"],
    "Keyboard": ["Keyboard/Keyboard.cpp"],
    "StopWatch": ["StopWatch/StopWatch.cpp"],
    "StopWatch2": ["StopWatch/StopWatch2.cpp"],
    "PingPong": ["PingPong/PingPong.cpp", "PingPong/Player.cpp"],
    "BitMachine": ["BitMachine/BitMachine.cpp"],
    "Performance": ["Performance/Performance.cpp"],
    "Handcrafted": ["Handcrafted/Handcrafted.cpp"],
}
