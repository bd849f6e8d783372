"""The scenery's layout: inside the tank, clear of the fish's swimmable space."""

from aquarium.render.scenery.layout import AIR_STONE_HEIGHT_M, air_stone_position
from aquarium.tank import DEFAULT_TANK, Tank


def test_air_stone_lies_on_the_floor_inside_the_tank_near_the_back():
    for tank in (DEFAULT_TANK, Tank(0.6, 0.3, 0.3), Tank(1.2, 0.5, 0.5)):
        p = air_stone_position(tank)
        assert p.shape == (3,)
        assert tank.contains(p)
        assert p[1] == AIR_STONE_HEIGHT_M  # its top face, on the floor (y = 0)
        assert p[2] < tank.centre[2]  # the back half (the back glass is at -z)
