"""The furnishing of the tank: rocks, driftwood, plants and the air stone, and the room
around the glass. :mod:`.layout` places them (pure numpy, no GL); the passes draw them."""
