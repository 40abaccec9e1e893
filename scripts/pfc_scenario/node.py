"""The driver node itself: checked private parameters and the entry point."""
import math

import rospy


def is_finite(value):
    """True for a finite int or float (a YAML string or list is not a number)."""
    return isinstance(value, (int, float)) and math.isfinite(value)


def is_positive(value):
    """True for a finite number > 0."""
    return is_finite(value) and value > 0.0


def is_finite_vector(value, size=3):
    """True for a list or tuple of `size` finite numbers."""
    return isinstance(value, (list, tuple)) and len(value) == size and all(
        is_finite(v) for v in value)


def checked_param(name, default, check, what):
    """The private parameter ~name (default when unset); RuntimeError naming the key, its value
    and `what` is expected when check(value) is false."""
    value = rospy.get_param("~" + name, default)
    if not check(value):
        raise RuntimeError("parameter ~%s = %r: %s" % (name, value, what))
    return value


def run_main(main):
    """Runs main() and returns its result (0 when it returns nothing); a ROS shutdown while it
    blocks ends it quietly. A refusal (RuntimeError, ValueError: a refused configuration, a
    stack that never came up, a bad parameter) is logged as one FATAL line with the reason and
    returns 1, so a required driver ends the launch and scripts/pfc_launch exits non-zero."""
    try:
        return main() or 0
    except rospy.ROSInterruptException:
        return 0
    except (RuntimeError, ValueError) as e:
        rospy.logfatal("%s: %s", rospy.get_name(), e)
        return 1


def start_driver(tag):
    """Starts the driver node `<tag>_driver`; returns (~out_dir, ~mav_name)."""
    rospy.init_node(tag + "_driver")
    return rospy.get_param("~out_dir"), rospy.get_param("~mav_name", "firefly1")


def position_param(name, default):
    """The private parameter ~name as a position: 3 finite numbers (RuntimeError otherwise)."""
    return [float(v) for v in checked_param(name, default, is_finite_vector, "3 finite numbers")]


def positive_params(**defaults):
    """The private parameters named by the keywords (their defaults), each a finite number > 0
    (RuntimeError otherwise), as a list of floats in the keywords' order."""
    return [float(checked_param(name, default, is_positive, "must be > 0"))
            for name, default in defaults.items()]
