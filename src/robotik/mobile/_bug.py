"""Bug algorithms on a grid: reactive navigation with a straight line and boundary following.

Grid model (shared by :func:`bug1` and :func:`bug2`)
----------------------------------------------------
- The robot moves between 4-connected cells (one orthogonal step at a time), so every step
  is collision-free under the grid's closed-cell convention and the trace never squeezes
  through a diagonal gap between two obstacle cells.
- The straight line from a cell to the goal is the 4-connected digital line: it steps to the
  next cell whose border the continuous segment crosses first (at an exact corner the row
  step comes first). Every step strictly reduces the distance to the goal.
- Boundary following is the right-hand rule (try right, straight, left, back), so the
  obstacle stays on the robot's right and the robot circles it **clockwise** as seen with y
  (rows) up, as the sheet asks. Outside the map counts as an obstacle.
- An obstacle is an 8-connected component of occupied cells (diagonal neighbours block a
  4-connected robot); the outside of the map and the cells touching it form one obstacle.
  Leaving a boundary straight into a *different* obstacle is allowed: it is the next hit.
- A following phase that repeats a state (cell, heading) has gone once around the obstacle.
- Both algorithms terminate by themselves (see their Notes); ``max_steps`` is an optional
  budget of moves on top, as for a robot with a limited battery.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import cast

import numpy as np
from numpy.typing import ArrayLike

from robotik.errors import NoPathFoundError

from ._grid import OccupancyGrid
from ._path import (
    BugPath,
    check_budget,
    check_cell,
    check_integer_cell,
    make_path,
)

__all__ = ["bug1", "bug2", "digital_line"]

Cell = tuple[int, int]
State = tuple[Cell, int]

#: Headings counter-clockwise (y = rows up): east, north, west, south.
HEADINGS: tuple[Cell, ...] = ((0, 1), (1, 0), (0, -1), (-1, 0))


#: the longest digital line (in steps): far beyond any map, and within memory (as a list
#: of cell tuples it takes about 1 GB)
_MAX_LINE = 10**7


def digital_line(start: ArrayLike, goal: ArrayLike) -> np.ndarray:
    """The 4-connected cells along the straight line from ``start`` to ``goal``.

    Parameters
    ----------
    start, goal : array_like of int, shape (2,)
        Cells ``(row, col)``.

    Returns
    -------
    ndarray of int64, shape (|dr| + |dc| + 1, 2)
        From start to goal; each step changes the row or the column by one, in the order in
        which the continuous segment between the cell centres crosses cell borders (row first
        at an exact corner), so every cell is touched by the segment.

    Raises
    ------
    ValueError
        For a start or goal that is not a cell of whole numbers, or cells more than
        10^7 steps apart (the line would not fit in memory: ``(0, 0)`` to ``(0, 1e300)``
        used to fill it until the process was killed).

    Examples
    --------
    >>> from robotik.mobile import digital_line
    >>> digital_line((0, 0), (1, 3)).tolist()
    [[0, 0], [0, 1], [1, 1], [1, 2], [1, 3]]
    """
    r, c = check_integer_cell(start, "start")
    gr, gc = check_integer_cell(goal, "goal")
    steps = abs(gr - r) + abs(gc - c)  # (Python ints: exact at any size)
    if steps > _MAX_LINE:
        raise ValueError(f"Expected start and goal at most {_MAX_LINE:.0e} steps apart (a line "
                         f"of 4-connected cells), got {steps:.3g} steps from {(r, c)} to "
                         f"{(gr, gc)}")
    return np.array(_line(r, c, gr, gc), dtype=np.int64)


def _line(r: int, c: int, gr: int, gc: int) -> list[Cell]:
    ar, ac = abs(gr - r), abs(gc - c)
    sr, sc = (1 if gr > r else -1), (1 if gc > c else -1)
    cells = [(r, c)]
    i = j = 0
    while i < ar or j < ac:
        # next crossing of a row border at t = (i + 1/2)/ar, of a column border at (j + 1/2)/ac
        if j == ac or (i < ar and (2 * i + 1) * ac <= (2 * j + 1) * ar):
            i += 1
            r += sr
        else:
            j += 1
            c += sc
        cells.append((r, c))
    return cells


class _Walker:
    """The robot on the grid: free-cell test, the trace, and right-hand boundary following."""

    def __init__(self, grid: OccupancyGrid, start: Cell, name: str,
                 max_steps: int | None) -> None:
        from scipy.ndimage import label

        self.occupied = grid.occupied
        self.n_rows, self.n_cols = grid.shape
        # obstacles as 8-connected components (a 4-connected robot cannot pass between
        # diagonal neighbours); the outside of the map is one obstacle with the cells on it
        padded = np.pad(self.occupied, 1, constant_values=True)
        self.labels = label(padded, structure=np.ones((3, 3), dtype=bool))[0]
        self.trace: list[Cell] = [start]
        self.hits: list[Cell] = []
        self.leaves: list[Cell] = []
        self.name = name
        self.max_steps = max_steps

    def move(self, *cells: Cell) -> None:
        """Step to ``cells`` in turn (4-connected moves), within the ``max_steps`` budget."""
        self.trace.extend(cells)
        if self.max_steps is not None and len(self.trace) - 1 > self.max_steps:
            del self.trace[self.max_steps + 1 :]
            raise NoPathFoundError(
                f"{self.name}: step limit max_steps={self.max_steps} reached at cell "
                f"{self.pos} before the goal"
            )

    @property
    def pos(self) -> Cell:
        return self.trace[-1]

    def free(self, cell: Cell) -> bool:
        r, c = cell
        return 0 <= r < self.n_rows and 0 <= c < self.n_cols and not self.occupied[r, c]

    def obstacle(self, cell: Cell) -> int:
        """The obstacle (component label) an occupied or outside cell belongs to."""
        r = min(max(cell[0] + 1, 0), self.n_rows + 1)
        c = min(max(cell[1] + 1, 0), self.n_cols + 1)
        return int(self.labels[r, c])

    def wall_step(self, heading: int) -> int:
        """One right-hand-rule step from the current cell; returns the new heading."""
        r, c = self.pos
        for turn in (-1, 0, 1, 2):  # right, straight, left, back
            h = (heading + turn) % 4
            nxt = (r + HEADINGS[h][0], c + HEADINGS[h][1])
            if self.free(nxt):
                self.move(nxt)
                return h
        return heading  # an enclosed cell: no move

    def start_following(self, blocked: Cell) -> int:
        """Record a hit at the current cell; the heading that puts ``blocked`` on the right."""
        self.hits.append(self.pos)
        d = (blocked[0] - self.pos[0], blocked[1] - self.pos[1])
        return (HEADINGS.index(d) + 1) % 4

    def follow(self, heading: int, stop: Callable[[Cell], bool]) -> tuple[bool, list[Cell]]:
        """Follow the boundary until ``stop(cell)`` (True) or once around it (False)."""
        seen: set[State] = {(self.pos, heading)}
        loop = [self.pos]
        while True:
            heading = self.wall_step(heading)
            loop.append(self.pos)
            if stop(self.pos):
                return True, loop
            state = (self.pos, heading)
            if state in seen:
                return False, loop
            seen.add(state)

    def result(self, grid: OccupancyGrid, line: list[Cell]) -> BugPath:
        cells = np.array(self.trace, dtype=np.int64)
        if len(cells) == 1:
            cells = np.vstack([cells, cells])
        stats = {"algorithm": self.name.lower(), "steps": len(self.trace) - 1,
                 "hits": len(self.hits)}
        return cast(BugPath, make_path(
            grid, cells, stats, length=float(len(self.trace) - 1), cls=BugPath,
            hit_points=np.array(self.hits, dtype=np.int64).reshape(-1, 2),
            leave_points=np.array(self.leaves, dtype=np.int64).reshape(-1, 2),
            m_line=np.array(line, dtype=np.int64),
        ))


def bug2(grid: OccupancyGrid, start: ArrayLike, goal: ArrayLike, *,
         max_steps: int | None = None) -> BugPath:
    """Bug2: follow the m-line, go clockwise around obstacles, leave on the line closer to goal.

    As on the sheet: compute the straight line from start to goal (the m-line) and move along
    it; at an obstacle, follow its boundary clockwise until the robot is back on the line at
    a point closer to the goal than where it hit the obstacle, from where the line does not
    run straight back into the same obstacle; then follow the line again. See the module
    notes for the grid model.

    Parameters
    ----------
    grid : OccupancyGrid
    start, goal : array_like of int, shape (2,)
        Free cells ``(row, col)``.
    max_steps : int, optional
        Budget of moves (>= 0). None (default): no budget; the algorithm terminates anyway.

    Returns
    -------
    BugPath
        The trace (4-connected cells, length = number of steps), ``hit_points``,
        ``leave_points`` and the ``m_line``. ``start == goal`` gives the zero-length path
        ``[start, start]``.

    Raises
    ------
    NoPathFoundError
        If the goal is unreachable: the robot went once around an obstacle (back to its hit
        point in the same state) without a leave point; or the goal was not reached within
        ``max_steps`` moves.
    ValueError
        If start or goal lie outside the map or in an obstacle.

    Notes
    -----
    "Closer to the goal" is measured along the m-line: a line cell with a larger index than
    the hit point. Each hit point is therefore strictly further along the line than the last,
    so the algorithm terminates after at most one loop per line cell.

    References
    ----------
    V. J. Lumelsky, A. A. Stepanov, "Path-planning strategies for a point mobile automaton
    moving amidst unknown obstacles of arbitrary shape", Algorithmica 2 (1987) 403-430.

    Examples
    --------
    >>> from robotik.mobile import OccupancyGrid, bug2
    >>> grid = OccupancyGrid.from_ascii('''
    ... .......
    ... ...#...
    ... ...#...
    ... .......
    ... ''')
    >>> path = bug2(grid, (2, 0), (2, 6))
    >>> path.hit_points.tolist(), path.leave_points.tolist()
    ([[2, 2]], [[2, 4]])
    >>> path.cells.tolist()   # clockwise: over the top of the obstacle
    [[2, 0], [2, 1], [2, 2], [3, 2], [3, 3], [3, 4], [2, 4], [2, 5], [2, 6]]
    """
    s = check_cell(grid, start, "start")
    g = check_cell(grid, goal, "goal")
    robot = _Walker(grid, s, "Bug2", check_budget(max_steps))
    line = _line(*s, *g)
    index = {cell: k for k, cell in enumerate(line)}
    k = 0
    while robot.pos != g:
        nxt = line[k + 1]
        if robot.free(nxt):
            robot.move(nxt)
            k += 1
            continue
        hit_k = k
        followed = robot.obstacle(nxt)

        def leave(cell: Cell, hit_k: int = hit_k, followed: int = followed) -> bool:
            if cell == g:
                return True
            j = index.get(cell)
            if j is None or j <= hit_k:
                return False
            ahead = line[j + 1]  # free, or another obstacle to hit next
            return robot.free(ahead) or robot.obstacle(ahead) != followed

        left, _ = robot.follow(robot.start_following(nxt), leave)
        if not left:
            raise NoPathFoundError(
                f"Bug2: goal {g} unreachable; went once around the obstacle hit at "
                f"{robot.hits[-1]} without a leave point on the m-line"
            )
        if robot.pos != g:
            robot.leaves.append(robot.pos)
            k = index[robot.pos]
    return robot.result(grid, line)


def bug1(grid: OccupancyGrid, start: ArrayLike, goal: ArrayLike, *,
         max_steps: int | None = None) -> BugPath:
    """Bug1: go once around each obstacle, then leave at its point closest to the goal.

    Move straight towards the goal; at an obstacle, follow its boundary clockwise all the way
    round (back to the hit point), remembering the boundary cell closest to the goal; return to
    that cell along the shorter way round the boundary and head straight for the goal from
    there. See the module notes for the grid model.

    Parameters
    ----------
    grid : OccupancyGrid
    start, goal : array_like of int, shape (2,)
        Free cells ``(row, col)``.
    max_steps : int, optional
        As for :func:`bug2`.

    Returns
    -------
    BugPath
        As for :func:`bug2`; ``m_line`` is the first straight line start -> goal (later lines
        start at the leave points).

    Raises
    ------
    NoPathFoundError
        If the goal is unreachable: from the closest boundary point the first step towards the
        goal runs into the same obstacle; or the goal was not reached within ``max_steps``
        moves.
    ValueError
        If start or goal lie outside the map or in an obstacle.

    Notes
    -----
    Each straight step reduces the Euclidean distance to the goal, and the leave point is no
    further from the goal than the hit point, so each hit is strictly closer to the goal than
    the one before: Bug1 terminates.

    References
    ----------
    V. J. Lumelsky, A. A. Stepanov, Algorithmica 2 (1987) 403-430.

    Examples
    --------
    >>> from robotik.mobile import OccupancyGrid, bug1
    >>> grid = OccupancyGrid.from_ascii('''
    ... .......
    ... ...#...
    ... ...#...
    ... .......
    ... ''')
    >>> path = bug1(grid, (2, 0), (2, 6))
    >>> path.hit_points.tolist(), path.leave_points.tolist()
    ([[2, 2]], [[2, 4]])
    >>> path.length   # 2 to the hit point, 10 once around, 4 back, 2 to the goal
    18.0
    """
    s = check_cell(grid, start, "start")
    g = check_cell(grid, goal, "goal")
    robot = _Walker(grid, s, "Bug1", check_budget(max_steps))
    first_line = _line(*s, *g)

    def distance(cell: Cell) -> float:
        return math.hypot(cell[0] - g[0], cell[1] - g[1])

    while robot.pos != g:
        line = _line(*robot.pos, *g)
        k = 0
        while robot.pos != g and robot.free(line[k + 1]):
            robot.move(line[k + 1])
            k += 1
        if robot.pos == g:
            break
        hit = robot.pos
        followed = robot.obstacle(line[k + 1])
        heading = robot.start_following(line[k + 1])
        reached, loop = robot.follow(heading, lambda cell: cell == g)
        if reached:
            break
        # loop = [hit, ..., current cell]; it closed on the hit point unless the boundary
        # walk entered a cycle elsewhere, where only the way back along the trace is known.
        closed = loop[-1] == loop[0]
        cycle = loop[:-1] if closed else loop
        best = int(np.argmin([distance(cell) for cell in cycle]))  # first of equals
        here = len(loop) - 1
        back = loop[best:here][::-1]
        forward = loop[1 : best + 1]
        robot.move(*(forward if closed and len(forward) <= len(back) else back))
        leave_at = loop[best]
        step = _line(*leave_at, *g)[1]
        if not robot.free(step) and robot.obstacle(step) == followed:  # e.g. hit is closest
            raise NoPathFoundError(
                f"Bug1: goal {g} unreachable; the closest point {leave_at} of the obstacle "
                f"hit at {hit} has no free step towards the goal"
            )
        robot.leaves.append(leave_at)
    return robot.result(grid, first_line)
