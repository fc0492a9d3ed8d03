"""The keyboard teleop's key handling and dead-man timeout (its ROS-free part)."""
import importlib.machinery
import importlib.util
import os

import nose.tools as nt

_path = os.path.join(os.path.dirname(__file__), "..", "scripts", "keyboard_teleop")
_loader = importlib.machinery.SourceFileLoader("keyboard_teleop", _path)
_spec = importlib.util.spec_from_loader("keyboard_teleop", _loader)
teleop = importlib.util.module_from_spec(_spec)
_loader.exec_module(teleop)


def test_keys_step_the_speed_within_the_limits():
    s = teleop.TeleopState(max_linear=0.4, max_angular=0.3, linear_step=0.1, angular_step=0.1)
    for _ in range(6):
        s.key("w", 0.0)
    nt.assert_almost_equal(s.command(0.0)[0], 0.4)
    for _ in range(5):
        s.key("a", 0.0)
    nt.assert_almost_equal(s.command(0.0)[1], 0.3)
    s.key("d", 0.0)
    nt.assert_almost_equal(s.command(0.0)[1], 0.2)
    s.key(" ", 0.1)
    nt.assert_equal(s.command(0.1), (0.0, 0.0))  # one stop...
    nt.assert_is_none(s.command(0.2))           # ...then silence, not overriding navigation


def test_the_deadman_stops_the_chair_once():
    s = teleop.TeleopState(deadman=0.6)
    s.key("w", 10.0)
    nt.assert_almost_equal(s.command(10.5)[0], 0.1)
    s.key("w", 10.5)  # a held key repeats: still driving
    nt.assert_almost_equal(s.command(11.0)[0], 0.2)
    nt.assert_equal(s.command(11.2), (0.0, 0.0))  # 0.7 s without a key
    nt.assert_is_none(s.command(11.3))
    s.key("w", 12.0)  # starts again from rest
    nt.assert_almost_equal(s.command(12.0)[0], 0.1)


def test_quit_and_other_keys():
    s = teleop.TeleopState()
    nt.assert_true(s.key("z", 0.0))  # ignored
    nt.assert_is_none(s.command(0.0))
    s.key("w", 0.0)
    nt.assert_false(s.key("q", 0.1))
    nt.assert_equal((s.linear, s.angular), (0.0, 0.0))


def test_bad_limits_are_named():
    with nt.assert_raises(ValueError) as e:
        teleop.TeleopState(deadman=0.0)
    nt.assert_in("deadman", str(e.exception))
