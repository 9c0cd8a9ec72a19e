"""``adapark._guard``: one thread at a time, reentrant, pickled free."""

import pickle
import threading

import pytest
from adapark import CallOrderError
from adapark._guard import ExclusiveGuard


def test_another_thread_is_refused_while_the_holder_reenters():
    guard = ExclusiveGuard("widget")
    inside, leave = threading.Event(), threading.Event()

    def hold():
        with guard, guard:  # reentrant in the holding thread
            inside.set()
            leave.wait(5)

    holder = threading.Thread(target=hold)
    holder.start()
    inside.wait(5)
    with pytest.raises(CallOrderError, match="this widget is in use by another thread"):
        with guard:
            pass
    leave.set()
    holder.join(5)
    with guard:  # free again
        pass


def test_an_error_inside_releases_the_guard_and_a_pickle_is_free():
    guard = ExclusiveGuard("environment")
    with pytest.raises(ValueError), guard:
        raise ValueError("inside")
    with guard:
        copy = pickle.loads(pickle.dumps(guard))
    assert copy.what == "environment"
    done = []
    t = threading.Thread(target=lambda: done.append(copy.__enter__()))
    t.start()
    t.join(5)
    assert done == [None], "the unpickled guard is not held"
