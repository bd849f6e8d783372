"""The window's event queue: order kept, pointer-move runs collapsed, wheel runs summed."""

import dataclasses

import pytest

from aquarium.app.events import (
    Char,
    EventQueue,
    Focus,
    Key,
    PointerButton,
    PointerMove,
    Resize,
    Wheel,
)

LEFT, CTRL, KEY_P = 0, 0x0002, 80  # glfw.MOUSE_BUTTON_LEFT, glfw.MOD_CONTROL, glfw.KEY_P


def test_a_run_of_moves_keeps_only_the_last_position():
    queue = EventQueue()
    for x in range(10):
        queue.submit(PointerMove(x, 2 * x))
    assert queue.flush() == [PointerMove(9, 18)]


def test_moves_on_either_side_of_a_press_stay_apart_and_in_order():
    queue = EventQueue()
    events = [
        PointerMove(1, 1),
        PointerMove(5, 6),
        PointerButton(LEFT, True, 0, 5, 6),
        PointerMove(7, 8),
        PointerMove(9, 9),
        PointerButton(LEFT, False, 0, 9, 9),
    ]
    for event in events:
        queue.submit(event)
    assert queue.flush() == [events[1], events[2], events[4], events[5]]


def test_wheel_deltas_sum_and_take_the_latest_position():
    queue = EventQueue()
    steps = [(0.0, 1.0), (0.5, 1.0), (0.0, -0.25)]
    for i, (dx, dy) in enumerate(steps):
        queue.submit(Wheel(dx, dy, 0, 10 + i, 20 + i))
    (wheel,) = queue.flush()
    assert (wheel.dx, wheel.dy) == (sum(s[0] for s in steps), sum(s[1] for s in steps))
    assert (wheel.x, wheel.y, wheel.mods) == (12, 22, 0)


def test_a_change_of_modifier_starts_a_new_wheel_event():
    queue = EventQueue()
    queue.submit(Wheel(0, 1, 0, 0, 0))
    queue.submit(Wheel(0, 2, CTRL, 0, 0))
    queue.submit(Wheel(0, 3, CTRL, 0, 0))
    assert queue.flush() == [Wheel(0, 1, 0, 0, 0), Wheel(0, 5, CTRL, 0, 0)]


def test_a_move_between_wheels_ends_the_wheel_run():
    queue = EventQueue()
    for event in (Wheel(0, 1, 0, 0, 0), PointerMove(3, 3), Wheel(0, 1, 0, 3, 3)):
        queue.submit(event)
    assert [type(e) for e in queue.flush()] == [Wheel, PointerMove, Wheel]


def test_other_events_are_never_merged():
    queue = EventQueue()
    events = [Key(KEY_P, True, False, 0), Key(KEY_P, True, True, 0), Key(KEY_P, True, True, 0),
              Char(ord("p")), Char(ord("p")), Resize(640, 480), Resize(800, 600),
              Focus(False), Focus(True)]
    for event in events:
        queue.submit(event)
    assert len(queue) == len(events)
    assert queue.flush() == events


def test_flush_empties_the_queue():
    queue = EventQueue()
    queue.submit(PointerMove(1, 2))
    assert len(queue.flush()) == 1
    assert queue.flush() == [] and len(queue) == 0
    queue.submit(PointerMove(3, 4))  # a new run starts after a flush
    assert queue.flush() == [PointerMove(3, 4)]


def test_events_are_immutable():
    with pytest.raises(dataclasses.FrozenInstanceError):
        PointerMove(1, 2).x = 3
