"""OccupancyGrid: construction, map files, coordinates, inflation and exact collision checks."""

from __future__ import annotations

import matplotlib.image
import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st
from mobile_helpers import segment_touches_cell

from robotik.mobile import OccupancyGrid


def brute_cells(p0, p1) -> set[tuple[int, int]]:
    rmin, rmax = sorted((p0[0], p1[0]))
    cmin, cmax = sorted((p0[1], p1[1]))
    return {(r, c) for r in range(int(np.floor(rmin)) - 1, int(np.ceil(rmax)) + 2)
            for c in range(int(np.floor(cmin)) - 1, int(np.ceil(cmax)) + 2)
            if segment_touches_cell(p0, p1, (r, c))}


CORNER_CASES = [
    ((0, 0), (1, 1)),          # diagonal through a corner
    ((0, 0), (2, 2)),
    ((0, 0), (-3, 3)),
    ((-0.5, -0.5), (1.5, 3.5)),  # slope 1/2 through corners
    ((0.5, 0), (0.5, 4)),      # along a cell edge
    ((0, 0.5), (3, 0.5)),
    ((0.5, 0.5), (0.5, 0.5)),  # a single point on a corner
    ((1, 1), (1, 1)),          # a single point at a centre
    ((0, 0), (0, 3)),
    ((0.5, -0.5), (2.5, 1.5)),  # corner to corner
    ((0.25, 0.0), (0.75, 1.0)),
    ((0.0, 0.0), (0.5, 0.5)),  # ends on a corner
]


@pytest.mark.parametrize(("p0", "p1"), CORNER_CASES)
def test_cells_touched_matches_exact_rational_clipping_on_corner_cases(p0, p1):
    grid = OccupancyGrid(np.zeros((2, 2), bool))
    got = [tuple(c) for c in grid.cells_touched(p0, p1).tolist()]
    assert len(got) == len(set(got)), "each cell once"
    assert set(got) == brute_cells(p0, p1)
    assert set(got) == set(map(tuple, grid.cells_touched(p1, p0).tolist())), "symmetric"


def test_cells_touched_matches_exact_clipping_on_random_and_lattice_segments(rng):
    grid = OccupancyGrid(np.zeros((2, 2), bool))
    floats = rng.uniform(-6, 6, size=(150, 2, 2))
    lattice = rng.integers(-8, 9, size=(150, 2, 2)) / 2.0  # many corners and edges
    # cell centres far apart: slopes like 15/13 that pass exactly through corners
    centres = rng.integers(-10, 11, size=(300, 2, 2)).astype(float)
    for p0, p1 in np.concatenate([floats, lattice, centres]):
        got = {tuple(c) for c in grid.cells_touched(p0, p1).tolist()}
        assert got == brute_cells(tuple(p0), tuple(p1)), (p0, p1)


def test_cells_touched_is_exact_a_rounding_error_away_from_corners_and_edges(rng):
    # end points on the half-cell lattice moved by 0 to 3 ulps: the segment passes a cell
    # corner or runs along an edge within rounding, and each cell is decided exactly (the
    # float computation alone gets about one in ten of these wrong)
    grid = OccupancyGrid(np.zeros((1, 1), bool))
    tiny = np.array([0.0, 2.0**-55, 2.0**-54, 2.0**-53, 1e-16, 3e-16])
    for _ in range(3000):
        p0, p1 = (rng.integers(-6, 7, size=(2, 2)) / 2.0
                  + rng.choice(tiny, size=(2, 2)) * rng.choice([-1.0, 1.0], size=(2, 2)))
        got = {tuple(c) for c in grid.cells_touched(p0, p1).tolist()}
        assert got == brute_cells(tuple(p0), tuple(p1)), (p0.tolist(), p1.tolist())


def test_segment_free_batch_equals_loop_over_shapes(rng):
    occ = rng.random((12, 15)) < 0.2
    grid = OccupancyGrid(occ)
    for shape in [(), (1,), (3, 1, 2)]:
        a = rng.uniform(-1, 15, size=(*shape, 2))
        b = rng.uniform(-1, 15, size=(*shape, 2))
        got = grid.segment_free(a, b)
        assert got.shape == shape
        flat_a, flat_b = a.reshape(-1, 2), b.reshape(-1, 2)
        expect = []
        for p, q in zip(flat_a, flat_b, strict=True):
            cells = brute_cells(tuple(p), tuple(q))
            expect.append(all(grid.contains_cell(c) and not occ[c] for c in cells))
        np.testing.assert_array_equal(got.reshape(-1), expect)


def test_segment_free_corner_convention_and_outside():
    grid = OccupancyGrid.from_ascii("..\n#.")  # row 0 = '#.', row 1 = '..'
    # (1, 0) -> (0, 1) passes the corner of the occupied cell (0, 0): collision
    assert not grid.segment_free([1, 0], [0, 1])
    assert grid.segment_free([1, 0], [1, 1])
    assert not grid.segment_free([1, 1], [1, 2])  # leaves the map
    assert not grid.segment_free([0, 1], [0, 0.5])  # ends on the obstacle's border


def test_is_free_closed_cells_and_batch_shapes(rng):
    grid = OccupancyGrid.from_ascii("...\n.#.\n...")
    assert grid.is_free([1.0, 1.0]).shape == ()
    assert not grid.is_free([1.0, 1.0])
    assert not grid.is_free([1.5, 1.5])  # corner of the obstacle
    assert grid.is_free([1.5, 2.0])
    assert not grid.is_free([-0.6, 0.0])
    # row -0.5 is the border between cell 0 and the outside, which counts as occupied
    assert not grid.is_free([-0.5, 0.0])
    pts = rng.uniform(-1, 3, size=(3, 1, 2, 2))
    loop = np.array([grid.is_free(p) for p in pts.reshape(-1, 2)]).reshape(3, 1, 2)
    np.testing.assert_array_equal(grid.is_free(pts), loop)


def test_world_grid_round_trip_and_mapping(rng):
    grid = OccupancyGrid(np.zeros((4, 6), bool), resolution=0.25, origin=(-1.0, 2.0))
    np.testing.assert_allclose(grid.world_from_grid([2, 3]), [-1.0 + 0.75, 2.0 + 0.5])
    for shape in [(), (1,), (3, 1, 2)]:
        cells = rng.uniform(-1, 6, size=(*shape, 2))
        back = grid.grid_from_world(grid.world_from_grid(cells))
        assert back.shape == (*shape, 2)
        np.testing.assert_allclose(back, cells, atol=1e-12)
    cells = grid.cell_from_world([[-1.0, 2.0], [-0.9, 2.2]])
    np.testing.assert_array_equal(cells, [[0, 0], [1, 0]])
    np.testing.assert_array_equal(grid.contains_cell([[0, 0], [4, 0], [3, 5], [0, -1]]),
                                  [True, False, True, False])


def test_from_ascii_orientation_and_characters():
    grid = OccupancyGrid.from_ascii("""
        #..@
        ....
    """)
    assert grid.shape == (2, 4)
    np.testing.assert_array_equal(grid.occupied, [[0, 0, 0, 0], [1, 0, 0, 1]])
    assert grid.to_ascii() == "#..#\n...."


def test_from_ascii_moving_ai_format():
    text = "type octile\nheight 3\nwidth 4\nmap\n.@T.\nG..S\nOW..\n"
    grid = OccupancyGrid.from_ascii(text)
    np.testing.assert_array_equal(grid.occupied, [[1, 1, 0, 0], [0, 0, 0, 0], [0, 1, 1, 0]])


@pytest.mark.parametrize(("text", "match"), [
    ("..\n...", "Expected every map line to have 2 characters"),
    ("..x", "Unknown map character 'x'"),
    ("", "empty map"),
    ("type octile\nheight 3\nwidth 2\nmap\n..\n..", "Header says height 3"),
    ("type octile\nheight 2\nwidth 2\n", "Expected a 'map' line"),
    ("type octile\nheight two\nwidth 2\nmap\n..\n..", "Expected a whole number after 'height'"),
])
def test_from_ascii_errors(text, match):
    with pytest.raises(ValueError, match=match):
        OccupancyGrid.from_ascii(text)


def test_from_image_round_trip(tmp_path, rng):
    occ = rng.random((7, 9)) < 0.3
    picture = np.where(occ[::-1, :, None], 0.0, 1.0) * np.ones(3)
    file = tmp_path / "map.png"
    matplotlib.image.imsave(file, picture)
    np.testing.assert_array_equal(OccupancyGrid.from_image(file).occupied, occ)
    grey = tmp_path / "grey.png"
    matplotlib.image.imsave(grey, np.where(occ[::-1], 0.2, 0.9), cmap="gray", vmin=0, vmax=1)
    np.testing.assert_array_equal(OccupancyGrid.from_image(grey, threshold=0.5).occupied, occ)
    with pytest.raises(ValueError, match="Expected threshold to be finite, got nan"):
        OccupancyGrid.from_image(grey, threshold=float("nan"))


def test_inflate_matches_brute_force_distance(rng):
    occ = rng.random((9, 11)) < 0.1
    grid = OccupancyGrid(occ)
    for radius in (0.3, 1.0, 1.5, 2.2):
        grown = grid.inflate(radius).occupied
        expect = np.zeros_like(occ)
        obstacles = [*map(tuple, np.argwhere(occ))]
        obstacles += [(r, c) for r in range(-1, 10) for c in (-1, 11)]
        obstacles += [(r, c) for r in (-1, 9) for c in range(-1, 12)]
        for r in range(9):
            for c in range(11):
                for orow, ocol in obstacles:
                    gap = np.hypot(max(abs(r - orow) - 1, 0), max(abs(c - ocol) - 1, 0))
                    if gap < radius:
                        expect[r, c] = True
                        break
        np.testing.assert_array_equal(grown, expect, err_msg=f"radius {radius}")
    np.testing.assert_array_equal(grid.inflate(0).occupied, occ)


def test_inflated_grid_keeps_disc_robot_clear(rng):
    occ = np.zeros((20, 20), bool)
    occ[8:12, 9] = True
    grown = OccupancyGrid(occ).inflate(1.3)
    # every point of a free inflated cell is at least 1.3 away from the obstacle squares
    free_cells = np.argwhere(grown.free)
    pts = free_cells + rng.uniform(-0.5, 0.5, size=free_cells.shape)
    obstacle = np.array([[8 - 0.5, 11.5], [9 - 0.5, 9 + 0.5]])  # row range, col range
    dr = np.maximum(np.maximum(obstacle[0, 0] - pts[:, 0], pts[:, 0] - obstacle[0, 1]), 0)
    dc = np.maximum(np.maximum(obstacle[1, 0] - pts[:, 1], pts[:, 1] - obstacle[1, 1]), 0)
    assert np.hypot(dr, dc).min() >= 1.3


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"occupied": np.zeros(3, bool)}, r"Expected occupied with shape \(n_rows, n_cols\)"),
    ({"occupied": np.full((2, 2), 0.5)}, "boolean array"),
    ({"occupied": np.zeros((2, 2), bool), "resolution": 0.0}, "resolution > 0"),
    ({"occupied": np.zeros((2, 2), bool), "origin": (1.0, 2.0, 3.0)}, r"origin with shape \(2,\)"),
])
def test_constructor_errors(kwargs, match):
    with pytest.raises(ValueError, match=match):
        OccupancyGrid(**kwargs)


def test_grid_is_read_only_and_keyword_only():
    occ = np.zeros((2, 2), bool)
    grid = OccupancyGrid(occ)
    occ[0, 0] = True
    assert not grid.occupied[0, 0], "the grid keeps its own copy"
    with pytest.raises(ValueError):
        grid.occupied[0, 0] = True
    with pytest.raises(TypeError):
        OccupancyGrid(occ, 0.5)  # type: ignore[misc]
    with pytest.raises(ValueError, match="Expected radius >= 0"):
        grid.inflate(-1.0)


def test_bad_shapes_name_the_argument():
    grid = OccupancyGrid(np.zeros((3, 3), bool))
    with pytest.raises(ValueError, match=r"Expected starts and ends with shapes that broadcast, "
                       r"got shapes \(3, 2\) and \(4, 2\)"):
        grid.segment_free(np.zeros((3, 2)), np.zeros((4, 2)))
    with pytest.raises(ValueError, match=r"Expected cells with shape \(\.\.\., 2\), got shape "
                       r"\(3,\)"):
        grid.contains_cell([1, 2, 3])
    with pytest.raises(ValueError, match="Expected positions with finite entries, got NaN"):
        grid.is_free([np.nan, 0.0])
    with pytest.raises(ValueError, match="Expected end with finite entries, got inf"):
        grid.cells_touched([0.0, 0.0], [np.inf, 1.0])


half_cells = st.integers(-12, 12).map(lambda k: k / 2.0)  # centres, edges and corners
anywhere = st.floats(-6.0, 6.0, allow_nan=False, allow_infinity=False)


@given(st.tuples(half_cells, half_cells), st.tuples(half_cells, half_cells))
def test_property_supercover_is_exact_on_the_half_cell_lattice(p0, p1):
    grid = OccupancyGrid(np.zeros((1, 1), bool))
    assert {tuple(c) for c in grid.cells_touched(p0, p1).tolist()} == brute_cells(p0, p1)


@given(st.tuples(anywhere, anywhere), st.tuples(anywhere, anywhere))
@example((0.0, 5.551115123125783e-17), (1.0, 1.0))   # found by hypothesis: hi + 0.5 rounds
@example((5.551115123125783e-17, 0.0), (1.0, 1.0))   # the row at column 0.5 rounds to 0.5
def test_property_supercover_is_exact_for_any_floats(p0, p1):
    grid = OccupancyGrid(np.zeros((1, 1), bool))
    assert {tuple(c) for c in grid.cells_touched(p0, p1).tolist()} == brute_cells(p0, p1)


@given(st.tuples(anywhere, anywhere), st.floats(0.01, 10.0), st.tuples(anywhere, anywhere))
def test_property_world_grid_round_trip(position, resolution, origin):
    grid = OccupancyGrid(np.zeros((2, 2), bool), resolution=resolution, origin=origin)
    back = grid.grid_from_world(grid.world_from_grid(position))
    np.testing.assert_allclose(back, position, atol=1e-9 * (1 + 10 / resolution))
