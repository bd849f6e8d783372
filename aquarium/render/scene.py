"""The whole picture: tank, fish and water, drawn for one camera into one framebuffer.

A :class:`Scene` owns the GPU resources of its passes; it draws into any framebuffer, so an
offscreen :class:`~aquarium.render.context.RenderTarget` and a window's screen share the code.
After :meth:`Scene.render` the frame block stays bound, so markers can be drawn on top with
``scene.markers``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import moderngl
import numpy as np

from aquarium.body import FishModel
from aquarium.render.appearance import FishAppearance, fish_appearance
from aquarium.render.cameras import Camera
from aquarium.render.contact_shadows import ContactShadowPass
from aquarium.render.context import RenderTarget, translucent_writes
from aquarium.render.features import SceneFeatures
from aquarium.render.fish_pass import FishPass
from aquarium.render.marker_pass import MarkerPass
from aquarium.render.picture_cache import PictureCache
from aquarium.render.scenery.layout import air_stone_position
from aquarium.render.scenery.scenery_pass import SceneryPass
from aquarium.render.selection_halo import SelectionHalo
from aquarium.render.tank_pass import TankPass
from aquarium.render.uniforms import FRAME
from aquarium.render.water.caustics import FLOOR_STRENGTH, caustic_step, caustic_uniforms
from aquarium.render.water.water_layer import WaterLayer
from aquarium.tank import DEFAULT_TANK, Tank


@dataclass(frozen=True)
class Lighting:
    """Light and water. Colours rgb 0..1; ``light_direction`` points towards the light."""

    light_direction: tuple[float, float, float] = (0.25, 1.0, 0.30)
    light_colour: tuple[float, float, float] = (1.0, 0.96, 0.88)
    ambient_top: tuple[float, float, float] = (0.30, 0.40, 0.43)
    ambient_bottom: tuple[float, float, float] = (0.20, 0.18, 0.14)
    water_colour: tuple[float, float, float] = (0.08, 0.25, 0.27)
    # The full scene's water just under the surface, where the light scattered from above
    # brightens it (drawn with the shafts: the same light).
    shallow_water_colour: tuple[float, float, float] = (0.12, 0.38, 0.44)
    extinction_per_m: float = 0.9
    depth_darkening: float = 0.35
    background: tuple[float, float, float] = (0.035, 0.04, 0.045)


class Scene:
    """Tank + fish + markers.

    Parameters
    ----------
    ctx : the GL context (offscreen or a window's).
    tank : the tank to draw.
    model : the fish body model (default: the 0.2 m carp).
    seed : seeds the gravel and the scenery's layout.
    lighting : light and water.
    features : which additions to the bare tank are drawn (default: the minimal scene).
    air_stone : (3,) m, where the bubbles rise from (default: the scenery's air stone).
    """

    def __init__(
        self,
        ctx: moderngl.Context,
        tank: Tank = DEFAULT_TANK,
        model: FishModel | None = None,
        seed: int = 0,
        lighting: Lighting | None = None,
        features: SceneFeatures | None = None,
        air_stone: np.ndarray | None = None,
    ):
        self.ctx = ctx
        # GL's defaults, set explicitly: every mesh here is wound counter-clockwise outside.
        ctx.front_face = "ccw"
        ctx.cull_face = "back"
        self.tank = tank
        self.lighting = lighting or Lighting()
        self._lighting_with_fog = self.lighting
        self.features = features if features is not None else SceneFeatures.minimal()
        self.frame_block = ctx.buffer(reserve=FRAME.dtype.itemsize, dynamic=True)
        self.tank_pass = TankPass(ctx, tank, seed=seed)
        self.scenery = SceneryPass(ctx, tank, seed=seed)
        self.fish = FishPass(ctx, model if model is not None else FishModel())
        self.fish.set_detail(self.features.fish_detail)
        self.halo = SelectionHalo(ctx, self.fish)
        self.selected: int | None = None  # the fish (row of the poses drawn) with a halo
        self._contact_shadows: ContactShadowPass | None = None  # built on first use
        self.markers = MarkerPass(ctx)
        self.water = WaterLayer(
            ctx, tank, self.lighting.light_direction,
            air_stone_position(tank) if air_stone is None else air_stone, seed=seed)
        self.time_s = 0.0  # the clock of the last frame drawn
        # The tank is static: for an unmoved camera its shaded pixels and depth are copied
        # from the last frame's, which on a software rasteriser saves most of a frame (fill).
        # With caustics the floor moves: the background leaves it out, and the floor picture
        # holds the background with the floor of one caustic step (15 a second).
        self._background = PictureCache(ctx)
        self._floor_picture = PictureCache(ctx)
        self._last_key: tuple[bytes, tuple] | None = None  # the camera and target last drawn

    def set_options(self, *, fog: bool, glass: bool) -> None:
        """Water fog (depth fading and darkening) and the glass edges on or off."""
        base = self._lighting_with_fog
        self.lighting = base if fog else replace(base, extinction_per_m=0.0, depth_darkening=0.0)
        self.tank_pass.show_glass = glass
        self.invalidate_background()

    def set_features(self, features: SceneFeatures) -> None:
        """Turn additions to the bare tank on or off (the window's panel toggles)."""
        self.features = features
        self.fish.set_detail(features.fish_detail)
        self.invalidate_background()

    def set_fish_looks(self, n_fish: int, seed: int = 0) -> FishAppearance:
        """Give ``n_fish`` fish their varieties and patterns (seeded); returns them."""
        appearance = fish_appearance(n_fish, seed=seed)
        if n_fish:
            self.fish.set_appearance(appearance)
        return appearance

    def frame_values(self, camera: Camera, time_s: float = 0.0) -> bytes:
        """The packed frame block for ``camera`` at ``time_s`` (s)."""
        lit = self.lighting
        direction = np.asarray(lit.light_direction, dtype=np.float64)
        strength = FLOOR_STRENGTH if self.features.caustics else 0.0
        return FRAME.pack(
            time_s=time_s,
            water_shallow=np.append(lit.shallow_water_colour,
                                    1.0 if self.features.shafts else 0.0),
            **caustic_uniforms(self.water.caustics.layers, strength, time_s),
            view_projection=camera.view_projection,
            camera=camera.ray_uniform,
            light_direction=np.append(direction / np.linalg.norm(direction), 0.0),
            light_colour=np.append(lit.light_colour, 1.0),
            ambient_top=np.append(lit.ambient_top, 1.0),
            ambient_bottom=np.append(lit.ambient_bottom, 1.0),
            water_colour=np.append(lit.water_colour, lit.extinction_per_m),
            tank_lower=np.append(self.tank.lower, 1.0),
            tank_upper=np.append(self.tank.upper, 1.0),
            viewport=np.asarray(camera.size, dtype=np.float64),
            depth_darkening=lit.depth_darkening,
        )

    def render(
        self,
        target: RenderTarget | moderngl.Framebuffer,
        camera: Camera,
        poses: np.ndarray | None = None,
        lengths: np.ndarray | None = None,
        visible: tuple[int, int, int, int] | None = None,
        time_s: float = 0.0,
    ) -> None:
        """Clear ``target`` and draw the tank with fish ``poses`` (K, 9) radians of
        ``lengths`` (K,) m (None: the model's length) seen by ``camera`` at ``time_s``, the
        clock what is animated moves by (plants, caustics, shafts, bubbles); one time, one
        picture.

        ``visible`` (x, y, width, height in GL pixels, origin bottom left) is the part of the
        picture anyone will see (a window's opaque panel covers the rest): pixels outside it
        may be left undrawn. The tank kept for the frames that follow is always whole, so a
        later frame drawn without ``visible`` (a screenshot) is complete.
        """
        framebuffer = target.framebuffer if isinstance(target, RenderTarget) else target
        self.time_s = float(time_s)
        self.frame_block.write(self.frame_values(camera, self.time_s))
        self.frame_block.bind_to_uniform_block(FRAME.binding)
        features = self.features
        self.water.use_textures(features)
        # A blit would also write the integer ID attachment, which GL forbids from a colour
        # source, so targets with IDs always draw the tank.
        # (A window's default framebuffer lists no attachments; it has one colour buffer.)
        cacheable = len(framebuffer.color_attachments or (None,)) == 1
        key = self._key(framebuffer, camera)
        fish = self.fish
        if poses is not None and len(poses):
            poses = np.asarray(poses, dtype=np.float64).reshape(-1, 9)
            if lengths is None:
                lengths = np.full(len(poses), fish.model.shape.length)
            fish.prepare(camera, poses, np.asarray(lengths, dtype=np.float64))
        else:
            fish.prepare(camera, np.zeros((0, 9)), np.zeros(0))
        self.halo.prepare(camera, self.selected, poses)
        if self.features.plants:
            self.scenery.set_plant_motion(self.time_s, poses)
        floor_key = ((key[0], caustic_step(self.time_s)), key[1])  # (view, step), shape
        if cacheable and self._background.holds(key):
            if not features.caustics:
                self._background.restore(framebuffer)
            elif self._floor_picture.holds(floor_key):
                self._floor_picture.restore(framebuffer)
            else:
                self._background.restore(framebuffer)
                self._draw_floor_picture(framebuffer, camera, floor_key)
            self.ctx.viewport = (0, 0, *camera.size)
            self._clip(framebuffer, visible)
            self._draw_moving()
        elif cacheable and key == self._last_key:
            # The camera has held still since the last frame: draw the tank alone once more,
            # whole, and keep it for the frames that follow.
            self._clear(target)
            self.ctx.viewport = (0, 0, *camera.size)
            self._draw_static(floor=not features.caustics)
            self._background.store(framebuffer, key)
            if features.caustics:
                self._draw_floor_picture(framebuffer, camera, floor_key)
            self._clip(framebuffer, visible)
            self._draw_moving()
        else:
            # A moving camera (or a target with IDs): what moves first, then the static parts
            # front to back, so pixels behind nearer ones fail the depth test before they
            # are shaded.
            self._clear(target)
            self.ctx.viewport = (0, 0, *camera.size)
            self._clip(framebuffer, visible)
            self._draw_moving()
            self._draw_static()
        if features.fish_detail or self.water.draws(features):
            # One block for all of them: on llvmpipe every change of the target's write masks
            # rebinds it and flushes the work queued so far (~0.5 ms a pass measured).
            with translucent_writes(self.ctx.fbo, ids=False):
                if features.fish_detail:
                    if self._contact_shadows is None:
                        self._contact_shadows = ContactShadowPass(self.ctx, fish)
                    self._contact_shadows.draw()
                self.water.draw(features, camera)
        fish.draw_fins()
        self._clip(framebuffer, None)
        self._last_key = key

    def _draw_static(self, floor: bool = True) -> None:
        """What the background cache holds: the scenery, the tank (without its ``floor``
        when that moves), the room."""
        if self.features.scenery:
            self.scenery.draw_static()
        if floor:
            self.tank_pass.draw_opaque(caustics=self.features.caustics)
        else:
            self.tank_pass.draw_walls()
        if self.features.room:
            self.scenery.draw_room()

    def _draw_floor_picture(self, framebuffer: moderngl.Framebuffer, camera: Camera,
                            floor_key: tuple) -> None:
        """Onto the background (without the floor) in ``framebuffer``: the floor with its
        caustics, behind what stands on it (the background's depth hides it there); kept as
        the floor picture until the caustics step on."""
        self.ctx.viewport = (0, 0, *camera.size)
        self.tank_pass.draw_floor(caustics=True)
        self._floor_picture.store(framebuffer, floor_key)

    def _draw_moving(self) -> None:
        """What is drawn afresh every frame, opaque: fish bodies (and the selected one's
        halo) and plants."""
        self.fish.draw_bodies()
        self.halo.draw()
        if self.features.plants:
            self.scenery.draw_plants()

    @staticmethod
    def _clip(framebuffer: moderngl.Framebuffer, visible: tuple | None) -> None:
        """Draw only inside ``visible`` (None: everywhere) from now on."""
        framebuffer.scissor = visible
        framebuffer.use()  # moderngl applies a framebuffer's scissor box when it is bound

    def _clear(self, target: RenderTarget | moderngl.Framebuffer) -> None:
        if isinstance(target, RenderTarget):
            target.clear(self.lighting.background)
        else:
            target.use()
            target.clear(*self.lighting.background, 1.0, depth=1.0)

    def _key(self, framebuffer: moderngl.Framebuffer, camera: Camera) -> tuple[bytes, tuple]:
        return camera.view_projection.tobytes() + camera.ray_uniform.tobytes(), (
            framebuffer.size, framebuffer.samples)

    def invalidate_background(self) -> None:
        """Forget the cached tank image (call when the tank or lighting changes)."""
        self._background.forget()
        self._floor_picture.forget()

    def release(self) -> None:
        self._background.release()
        self._floor_picture.release()
        self.tank_pass.release()
        self.scenery.release()
        self.halo.release()
        self.fish.release()
        self.markers.release()
        self.water.release()
        if self._contact_shadows is not None:
            self._contact_shadows.release()
        self.frame_block.release()
