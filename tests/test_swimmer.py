"""The procedural swimmer measured from its output, with kinematics computed here.

Every number a test checks is measured from the pose arrays the swimmer returns (G, heading,
pitch, bends), through a skeleton computed independently in this file from DESIGN.md: links
behind G of L/7, L/7, L/7 and 2L/7, each bend turning the rest of the body to the fish's left.
"""

from __future__ import annotations

import numpy as np
import pytest

from aquarium.errors import AquariumError
from aquarium.motion.segmentation import segment_track
from aquarium.pose import PoseTrack, body_rotation, wrap_angle
from aquarium.swimmer.swim_kinematics import head_recoil, tail_excursion, wave_bends
from aquarium.swimmer.swim_steering import turn_clearance, turn_shape
from aquarium.swimmer.swim_style import CARP
from aquarium.swimmer.swimmer import Swimmer
from aquarium.tank import DEFAULT_TANK, Tank

FPS = 30.0
BASIC_DEG = 4.0  # paper 4.1.1: a basic posture has every bend within +-4 degrees

# A tank so large that steady swimmers meet no wall in the frames the tests run.
OPEN_WATER = Tank(60.0, 3.0, 60.0)


# -- measurements, independent of the swimmer's code --------------------------------------------


def tail_tip(poses: np.ndarray, length: float) -> np.ndarray:
    """World position (..., 3) of the tail tip (joint 7) for poses (..., 9) of a fish ``length`` m.

    In the fish frame (x forward, y up, -z the fish's left) the links behind G point backwards,
    each turned to the left by the sum of the bends in front of it.
    """
    links = np.array([1.0, 1.0, 1.0, 2.0]) * length / 7.0
    swing = np.cumsum(poses[..., 5:9], axis=-1)
    local = np.stack(
        [
            -(links * np.cos(swing)).sum(-1),
            np.zeros(poses.shape[:-1]),
            -(links * np.sin(swing)).sum(-1),
        ],
        axis=-1,
    )
    rotation = body_rotation(poses[..., 3], poses[..., 4])
    return poses[..., :3] + np.einsum("...ij,...j->...i", rotation, local)


def upward_crossings(signal: np.ndarray) -> np.ndarray:
    """Fractional frame indices where ``signal`` (N,) crosses its mean going up."""
    centred = signal - signal.mean()
    i = np.flatnonzero((centred[:-1] < 0) & (centred[1:] >= 0))
    return i + centred[i] / (centred[i] - centred[i + 1])


def speeds(positions: np.ndarray) -> np.ndarray:
    """Speed (N-1,) m/s between consecutive positions (N, 3)."""
    return np.linalg.norm(np.diff(positions, axis=0), axis=-1) * FPS


def runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(start, stop) of every run of True in ``mask`` (N,), stop exclusive."""
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True))


def basic_postures(poses: np.ndarray) -> np.ndarray:
    """(N,) bool: every bend within +-4 degrees."""
    return np.all(np.abs(np.degrees(poses[:, 5:9])) <= BASIC_DEG, axis=-1)


# -- fixtures -----------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def steady():
    """Five fish swimming without pause in open water: (swimmer, poses (N, K, 9)), 5 s dropped."""
    swimmer = Swimmer(5, tank=OPEN_WATER, fps=FPS, seed=11, style=CARP.steady())
    poses = swimmer.run(750)
    return swimmer, poses[150:]


@pytest.fixture(scope="module")
def carp():
    """Twenty beat-and-glide carp in the default tank for 100 s: (swimmer, poses (N, K, 9))."""
    swimmer = Swimmer(20, tank=DEFAULT_TANK, fps=FPS, seed=5)
    return swimmer, swimmer.run(3000)


# -- the body wave ------------------------------------------------------------------------------


def test_steady_swimming_keeps_a_carp_strouhal_number(steady):
    swimmer, poses = steady
    for k, length in enumerate(swimmer.lengths):
        track = poses[:, k]
        heading = np.arctan2(-np.diff(track[:, 2]), np.diff(track[:, 0]))
        assert np.ptp(np.unwrap(heading)) < np.radians(1.0)  # straight: no turns in open water
        path = np.mean(heading)
        left = np.array([-np.sin(path), 0.0, -np.cos(path)])
        lateral = (tail_tip(track, length) - track[:, :3]) @ left
        up = upward_crossings(lateral)
        cycles = [
            np.ptp(lateral[int(a) : int(b) + 2]) for a, b in zip(up[:-1], up[1:], strict=True)
        ]
        excursion = float(np.median(cycles))  # peak-to-peak tail-tip excursion, m
        frequency = (len(up) - 1) / ((up[-1] - up[0]) / FPS)
        speed = float(speeds(track[:, :3]).mean())
        strouhal = frequency * excursion / speed
        assert 1.0 <= frequency <= 5.0
        assert 0.15 <= excursion / length <= 0.25
        assert 0.2 <= strouhal <= 0.4, (k, frequency, excursion, speed)


def test_the_body_wave_travels_head_to_tail_and_grows_towards_the_tail(steady):
    swimmer, poses = steady
    for k in range(swimmer.n_fish):
        bends = poses[:, k, 5:9]
        frequency = (len(upward_crossings(bends[:, 3])) - 1) / (len(bends) / FPS)
        # Complex amplitude of each bend at the beat frequency (fitted over whole frames).
        t = np.arange(len(bends)) / FPS
        best = max(
            np.linspace(0.9, 1.1, 81) * frequency,
            key=lambda f: np.abs(np.exp(-2j * np.pi * f * t) @ bends[:, 3]),
        )
        phasor = np.exp(-2j * np.pi * best * t) @ (bends - bends.mean(0)) * 2 / len(t)
        amplitude = np.abs(phasor)
        lag = -np.angle(phasor[1:] / phasor[:-1])  # phase by which a_{i+1} trails a_i
        assert np.all(np.diff(amplitude) > 0), amplitude
        assert amplitude[0] < 0.5 * amplitude[3]
        assert np.all((lag > 0) & (lag < np.pi)), lag
        # Joints are L/7 apart: a lag of 2 pi / 7 / wavelength per joint.
        wavelength = 2 * np.pi / 7 / lag.mean()
        assert 0.8 <= wavelength <= 1.0


def test_the_head_recoils_during_beats_but_the_path_stays_straight(steady):
    swimmer, poses = steady
    heading = np.degrees(np.unwrap(poses[:, :, 3], axis=0))
    wobble = heading - heading.mean(axis=0)
    # A few degrees of yaw each way, in time with the beat, while G's path does not turn.
    assert np.all((np.ptp(wobble, axis=0) > 2.0) & (np.ptp(wobble, axis=0) < 15.0))


# -- beat and glide -----------------------------------------------------------------------------


def test_glides_are_basic_postures_in_which_the_fish_slows(carp):
    swimmer, poses = carp
    glides = 0
    for k in range(swimmer.n_fish):
        track = poses[:, k]
        speed = speeds(track[:, :3])
        straight = np.all(track[:, 5:9] == 0.0, axis=-1)
        for start, stop in runs(basic_postures(track)):
            if start == 0 or stop == len(track):
                continue  # a glide cut by the run's ends
            assert stop - start >= 4, "a basic posture that lasts under 4 frames"
            inner = [i for i in range(start + 1, stop) if straight[i] and straight[i - 1]]
            if len(inner) >= 3:
                glides += 1
                # Drag only: the speed falls from each straight frame to the next.
                assert np.all(np.diff(speed[inner[0] - 1 : inner[-1]]) < 0)
    assert glides > 20 * 10  # beat-and-glide: many glides per fish in 100 s


def test_beats_leave_the_basic_posture_and_speed_the_fish_up(carp):
    swimmer, poses = carp
    gains = []
    for k in range(swimmer.n_fish):
        track = poses[:, k]
        speed = speeds(track[:, :3])
        for start, stop in runs(~basic_postures(track)):
            if start == 0 or stop >= len(track) - 1:
                continue
            assert np.abs(np.degrees(track[start:stop, 5:9])).max() > 6.0
            gains.append(speed[stop - 1] - speed[start - 1])
    assert len(gains) > 200
    assert np.median(gains) > 0  # bursts accelerate


def test_beat_frequency_and_speed_are_those_of_carp(carp):
    swimmer, poses = carp
    tail = np.degrees(poses[:, :, 8])
    for k, length in enumerate(swimmer.lengths):
        up = upward_crossings(tail[:, k])
        periods = np.diff(up) / FPS
        beats = periods[periods < 1.0]  # one beat each; longer gaps span a glide
        assert 1.0 <= 1.0 / np.median(beats) <= 5.0
        speed = speeds(poses[:, k, :3]) / length
        assert 0.3 < np.median(speed) < 2.0  # body lengths per second
        assert speed.max() < 3.0


# -- turns --------------------------------------------------------------------------------------


def test_turns_go_both_ways_with_the_bends_biased_to_the_turn_side(carp):
    swimmer, poses = carp
    left = right = 0
    rates = []
    for k in range(swimmer.n_fish):
        track = poses[:, k]
        heading = np.unwrap(track[:, 3])  # continuous: a U-turn either way keeps its sign
        basic = runs(basic_postures(track))
        for (_, before), (after, _) in zip(basic[:-1], basic[1:], strict=True):
            # The beats between two basic postures, from the last one before to the first after.
            change = heading[after] - heading[before - 1]
            # The mean over a burst cancels the wave only roughly (bursts are not whole beats):
            # below 30 degrees a small turn's bias can drown in what is left of the wave.
            if abs(change) < np.radians(30.0):
                continue
            bias = track[before:after, 5:9].sum(axis=-1).mean()
            assert np.sign(bias) == np.sign(change), (k, before, np.degrees(change))
            left += change > 0
            right += change < 0
            rates.append(np.degrees(abs(change)) / ((after - before + 1) / FPS))
    assert left > 40 and right > 40
    # Routine turns: tens to a few hundred degrees per second on average over the turn.
    assert 30.0 < np.median(rates) < 400.0


def test_a_left_turn_bends_the_body_into_a_c_to_the_left():
    # Positive ry turns towards -z (the fish's left). With all bends positive the tail tip must
    # lie on the left too, i.e. the body is a C opening to the side the fish turns to.
    pose = np.array([0.0, 0.2, 0.0, 0.0, 0.0, *np.radians([10.0, 10.0, 10.0, 10.0])])
    assert tail_tip(pose, 0.2)[2] < 0.0
    # And the swimmer's turns carry that sign: on a fish in open water, averaged over a beat
    # (which cancels the wave and leaves the bias), the bends lean to the side G's path turns to.
    swimmer = Swimmer(1, tank=OPEN_WATER, fps=FPS, seed=3)
    poses = swimmer.run(1500)[:, 0]
    path = np.unwrap(np.arctan2(-np.diff(poses[:, 2]), np.diff(poses[:, 0])))
    # About one beat (measured from the tail's crossings within bursts).
    periods = np.diff(upward_crossings(poses[:, 8]))
    beat = int(round(np.median(periods[periods < FPS])))
    window = np.ones(beat) / beat
    yaw_rate = np.convolve(np.diff(path) * FPS, window, mode="valid")  # rad/s of G's path
    lean = np.convolve(poses[1:-1, 5:9].sum(-1), window, mode="valid")
    turning = np.abs(yaw_rate) > np.radians(60.0)
    assert turning.sum() > 30
    assert np.all(np.sign(lean[turning]) == np.sign(yaw_rate[turning]))


def test_segmented_turns_are_mostly_moderate_with_straight_bursts_among_them(carp):
    # What the segment library built from this output holds (paper 4.1 rules, the
    # segmentation module): turns of many sizes both ways, U-turns a minority, and a fair share
    # of straight accelerating bursts, as carp in a tank show (walls force the sharp turns).
    swimmer, poses = carp
    n_frames, k = poses.shape[:2]
    frame = np.repeat(np.arange(n_frames), k)
    track = PoseTrack(
        poses.reshape(-1, 9), frame / FPS, frame, {"fish": np.tile(np.arange(k), n_frames)}
    )
    library = segment_track(track, "swum.csv", body_length_m=0.2)
    labels = np.array([segment.label for segment in library.segments])
    turned = np.degrees([segment.poses[-1, 3] for segment in library.segments])
    is_turn = np.isin(labels, ["left_turn", "right_turn"])
    turns = turned[is_turn]
    size = np.abs(turns)
    assert np.all(np.sign(turns) == np.where(labels[is_turn] == "left_turn", 1, -1))
    assert len(turns) > 20 * 20
    assert 30.0 <= np.median(size) <= 90.0
    assert np.mean(size >= 120.0) < 0.35  # U-turns are a minority
    assert np.mean(size > 200.0) < 0.01  # and never a turn and a half in one burst
    # Several sizes, each way.
    for side in (turns > 0, turns < 0):
        counts = np.histogram(size[side], bins=[15, 45, 90, 135, 200])[0]
        assert np.all(counts >= 0.03 * len(turns)), counts
    vibrations = np.isin(labels, ["acceleration", "left_turn", "right_turn"])
    assert np.mean(labels[vibrations] == "acceleration") >= 0.2
    # Glides at several speeds, and depth changes up and down.
    glides = np.array([s.v_begin for s in library.segments if s.label == "deceleration"])
    assert np.percentile(glides, 90) > 1.5 * np.percentile(glides, 10)
    climbed = np.array([segment.poses[-1, 1] for segment in library.segments])
    assert np.sum(climbed > 0.02) > 50 and np.sum(climbed < -0.02) > 50


# -- depth --------------------------------------------------------------------------------------


def test_depth_changes_by_pitch_and_the_fish_levels_off(carp):
    swimmer, poses = carp
    pitch = np.degrees(poses[:, :, 4])
    height = poses[:, :, 1]
    climb = np.diff(height, axis=0) * FPS
    assert np.all(np.ptp(height, axis=0) > 0.05)  # every fish changes depth
    # G rises when the nose is up and sinks when it is down.
    moving = np.abs(pitch[1:]) > 3.0
    assert np.all(np.sign(climb[moving]) == np.sign(pitch[1:][moving]))
    # Pitch returns to level: most of the time the fish swims nearly level.
    assert np.mean(np.abs(pitch) < 3.0) > 0.5
    assert np.abs(pitch).max() < 30.0


# -- the tank -----------------------------------------------------------------------------------


def test_every_fish_stays_half_a_body_length_inside_the_tank(carp):
    swimmer, poses = carp
    margin = 0.5 * swimmer.lengths[None, :, None]
    g = poses[:, :, :3]
    assert np.all(g >= DEFAULT_TANK.lower + margin)
    assert np.all(g <= DEFAULT_TANK.upper - margin)
    # ...while using the tank: each fish comes within a body length of the end walls.
    allowed = DEFAULT_TANK.width / 2 - margin[0, :, 0]
    assert np.all(np.abs(g[:, :, 0]).max(axis=0) > allowed - swimmer.lengths)


@pytest.mark.parametrize(
    "tank", [Tank(0.7, 0.34, 0.45), Tank(0.45, 0.35, 0.7), Tank(2.0, 0.6, 1.2)], ids=str
)
def test_fish_stay_inside_other_tanks(tank):
    swimmer = Swimmer(30, tank=tank, fps=FPS, seed=8)
    g = swimmer.run(2000)[:, :, :3]
    margin = 0.5 * swimmer.lengths[None, :, None]
    assert np.all((g >= tank.lower + margin) & (g <= tank.upper - margin))


@pytest.mark.parametrize("length", [0.05, 0.25])
def test_small_and_large_fish_swim_inside_the_default_tank(length):
    swimmer = Swimmer(20, body_length=length, fps=FPS, seed=2)
    g = swimmer.run(2000)[:, :, :3]
    margin = 0.5 * swimmer.lengths[None, :, None]
    assert np.all((g >= DEFAULT_TANK.lower + margin) & (g <= DEFAULT_TANK.upper - margin))
    # ...and they swim: tens of body lengths each, over a good part of the tank's length.
    path = np.linalg.norm(np.diff(g, axis=0), axis=-1).sum(axis=0)
    assert np.all(path > 30.0 * swimmer.lengths)
    room = DEFAULT_TANK.width - swimmer.lengths
    assert np.all(np.ptp(g[:, :, 0], axis=0) > 0.3 * room)


def test_a_tank_too_small_for_the_fish_is_refused_in_one_line():
    with pytest.raises(AquariumError, match="too small") as err:
        Swimmer(3, tank=Tank(0.4, 0.3, 0.4), body_length=0.2)
    assert "\n" not in str(err.value)
    # The message offers a length that fits, and that length does fit.
    with pytest.raises(AquariumError, match=r"at most ([0-9.]+) m fits") as err:
        Swimmer(3, body_length=0.3)
    fits = float(str(err.value).rsplit("at most ", 1)[1].split(" ")[0])
    assert 0.25 <= fits < 0.3
    Swimmer(3, body_length=fits)


# -- the start ------------------------------------------------------------------------------------


def test_fish_start_spread_over_the_tank_apart_and_out_of_step():
    swimmer = Swimmer(10, seed=0)
    first = swimmer.poses  # frame 0, before any step
    g = first[:, :3]
    margin = 0.5 * swimmer.lengths[:, None]
    assert np.all((g >= DEFAULT_TANK.lower + margin) & (g <= DEFAULT_TANK.upper - margin))
    apart = np.linalg.norm(g[:, None] - g[None, :], axis=-1)[np.triu_indices(10, 1)]
    assert apart.min() > 0.03  # metres between any two G
    # Spread: over most of the tank's length, both halves of its depth and height.
    room = DEFAULT_TANK.size - 2 * margin.max()
    assert np.ptp(g[:, 0]) > 0.6 * room[0]
    assert np.ptp(g[:, 1]) > 0.4 * room[1] and np.ptp(g[:, 2]) > 0.4 * room[2]
    # Headings of all sorts (not all along one axis), and not all beating in step: some fish
    # start mid-beat (bent), some gliding (straight), at different phases.
    heading = first[:, 3]
    assert np.abs(np.mean(np.exp(1j * heading))) < 0.6
    bent = np.abs(first[:, 5:9]).max(axis=1) > np.radians(BASIC_DEG)
    assert 2 <= bent.sum() <= 8
    assert len(np.unique(np.round(first[bent, 8], 6))) == bent.sum()
    poses = swimmer.run(60)
    first_beat = np.argmax(np.abs(poses[:, :, 8]) > np.radians(BASIC_DEG), axis=0)
    assert len(np.unique(first_beat)) >= 5
    # The first step goes on from frame 0 without a jump.
    assert np.abs(np.degrees(poses[0, :, 5:9] - first[:, 5:9])).max() < 20.0
    assert np.linalg.norm(poses[0, :, :3] - g, axis=-1).max() < 0.02


def test_many_fish_start_apart():
    swimmer = Swimmer(200, body_length=0.05, seed=4)
    g = swimmer.poses[:, :3]
    apart = np.linalg.norm(g[:, None] - g[None, :], axis=-1)
    np.fill_diagonal(apart, np.inf)
    assert apart.min() > 0.2 * swimmer.lengths.max()


# -- continuity, determinism, the API -----------------------------------------------------------


def test_nothing_jumps_from_one_frame_to_the_next(carp):
    swimmer, poses = carp
    step = np.linalg.norm(np.diff(poses[:, :, :3], axis=0), axis=-1)
    assert step.max() < 3.0 * swimmer.lengths.max() / FPS  # under 3 body lengths per second
    turn = np.degrees(np.abs(wrap_angle(np.diff(poses[:, :, 3], axis=0))))
    assert turn.max() < 30.0  # degrees per frame
    pitch = np.degrees(np.abs(np.diff(poses[:, :, 4], axis=0)))
    assert pitch.max() < 2.0
    bends = np.degrees(np.abs(np.diff(poses[:, :, 5:9], axis=0)))
    assert bends.max() < 20.0


def test_same_seed_same_swimming_other_seed_other_swimming():
    a = Swimmer(4, seed=7).run(200)
    b = Swimmer(4, seed=7).run(200)
    c = Swimmer(4, seed=8).run(200)
    assert np.array_equal(a, b)
    assert not np.allclose(a, c)


def test_step_run_and_lengths_follow_the_api():
    one = Swimmer(1, body_length=0.15, seed=1)
    assert one.lengths.shape == (1,) and one.lengths[0] == 0.15
    many = Swimmer(50, body_length=0.2, seed=1)
    assert many.lengths.shape == (50,)
    assert np.all((many.lengths >= 0.18) & (many.lengths <= 0.22)) and np.ptp(many.lengths) > 0
    first = many.step()
    assert first.shape == (50, 9) and first.dtype == np.float64
    rest = many.run(10)
    assert rest.shape == (10, 50, 9)
    assert not np.array_equal(rest[0], first)  # run continues from where step left off
    # The returned arrays are copies: changing them does not change the swimming.
    again = Swimmer(50, body_length=0.2, seed=1)
    again.step()[:] = 0.0
    assert np.array_equal(again.run(10), rest)


def test_heading_stays_wrapped(carp):
    _, poses = carp
    assert np.all((poses[:, :, 3] >= -np.pi) & (poses[:, :, 3] < np.pi))


# -- the helpers the swimmer plans with ---------------------------------------------------------


def test_tail_excursion_matches_the_skeleton_swept_through_one_beat():
    amplitudes = np.radians([[3.0, 6.0, 9.0, 14.0], [2.0, 4.0, 8.0, 16.0]])
    lag = np.array([1.0, 0.8])
    gain = np.array([0.3, 0.0])
    predicted = tail_excursion(amplitudes, lag, gain, samples=256)
    phase = np.arange(256) / 256
    for k in range(2):
        bends = amplitudes[k] * np.sin(2 * np.pi * phase[:, None] - lag[k] * np.arange(4))
        np.testing.assert_allclose(wave_bends(phase, amplitudes[k], lag[k]), bends, atol=1e-12)
        poses = np.zeros((256, 9))
        poses[:, 3] = head_recoil(bends, gain[k])  # the head turns, the path stays along +x
        poses[:, 5:9] = bends
        lateral = -tail_tip(poses, 1.0)[:, 2]  # left of +x is -z
        assert predicted[k] == pytest.approx(np.ptp(lateral), rel=1e-9)


def test_turn_clearance_follows_the_geometry_of_a_turn():
    box = (np.array([[-1.0, 0.0, -1.0]]), np.array([[1.0, 1.0, 1.0]]))
    position = np.array([[0.0, 0.5, 0.0]])
    changes = np.radians([[0.0, 90.0, -90.0]])
    clearance = turn_clearance(
        position,
        np.zeros(1),
        turn_shape(changes, samples=64),
        changes,
        np.full((1, 3), 0.5),
        np.array([0.2]),
        *box,
    )
    # Straight on: 0.5 m then 0.2 m along +x from the centre leaves 0.3 m to the wall at x = 1.
    assert clearance[0, 0] == pytest.approx(0.3, abs=1e-3)
    # A left turn (positive) swings towards -z, a right turn towards +z: mirror images.
    assert clearance[0, 1] == pytest.approx(clearance[0, 2], abs=1e-9)
    path = turn_shape(changes, samples=64)[:, 0, 1]  # forward + 1j * left, unit length
    assert path[-1].imag > 0.4 and path[-1].real > 0.4  # a quarter turn ends ahead and left
