"""Claims of the documentation pages that no other docs test pins: the pages' commands are
valid command lines, the numbers quoted in prose are what robotik computes, and the code
blocks of the pages without a docs test of their own (quick start, DH, exercises, the teach
pendant) run and print what their comments say."""

from __future__ import annotations

import contextlib
import importlib
import inspect
import io
import re
import runpy
import shlex
import warnings
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
# the chapter pages (benchmarks.md and benchmarks_table.md are generated elsewhere)
PAGES = ["index", "quickstart", "conventions", "rotations", "transforms", "dh",
         "inverse_kinematics", "velocity_kinematics", "dynamics", "motion", "parallel",
         "kalman", "mobile", "viewer", "exercises", "gallery", "glossary", "coming_from"]


def text(page: str) -> str:
    return (DOCS / f"{page}.md").read_text(encoding="utf-8")


def flat(page: str) -> str:
    """The page with line breaks and runs of spaces folded (for quoted phrases)."""
    return " ".join(text(page).split())


def blocks(page: str) -> list[str]:
    return re.findall(r"```python\n(.*?)```", text(page), flags=re.S)


def run(code: str, namespace: dict[str, Any], name: str) -> str:
    """Execute ``code`` in ``namespace``; what it printed."""
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, name, "exec"), namespace)
    return out.getvalue()


# --- command lines ---------------------------------------------------------------------

def robotik_commands() -> list[tuple[str, str]]:
    """Every ``python -m robotik ...`` command the pages quote, as (page, command)."""
    found = []
    for page in PAGES:
        body = text(page)
        for block in re.findall(r"```bash\n(.*?)```", body, flags=re.S):
            for line in block.splitlines():
                for part in line.split("#")[0].split("&&"):
                    if "python -m robotik" in part:
                        found.append((page, part.strip()))
        prose = re.sub(r"```.*?```", "", body, flags=re.S)
        for code in re.findall(r"`([^`]*python\s+-m\s+robotik[^`]*)`", prose):
            found.append((page, " ".join(code.split())))  # a span may break across lines
    return found


def test_the_pages_quote_robotik_commands() -> None:
    pages = {page for page, _ in robotik_commands()}
    assert {"quickstart", "motion", "exercises", "dh", "inverse_kinematics"} <= pages


@pytest.mark.parametrize(("page", "command"), robotik_commands())
def test_every_quoted_command_line_is_valid(page: str, command: str) -> None:
    # motion.md quoted "python -m robotik tour motion", which the command line rejected
    # (chapters are chosen with --chapter)
    from robotik.__main__ import build_parser
    from robotik.tour import CHAPTERS

    words = shlex.split(command)
    assert words[:3] == ["python", "-m", "robotik"], command
    try:
        args = build_parser().parse_args(words[3:])
    except SystemExit as exc:  # --help exits with 0, an invalid command line with 2
        assert exc.code == 0, f"{page}.md: {command!r} is not a valid command line"
        return
    if args.command == "tour":
        chapters = [*getattr(args, "names", []), *(args.chapter or [])]
        assert all(name in CHAPTERS for name in chapters), command


# --- quick start -----------------------------------------------------------------------

def test_quickstart_block_returns_the_angles_it_started_from() -> None:
    (block,) = blocks("quickstart")
    namespace: dict[str, Any] = {}
    run(block, namespace, "quickstart.md")
    rot = namespace["rot"]
    angles = rot.euler_from_matrix(namespace["R"], "ZYZ", extrinsic=False)
    np.testing.assert_allclose(angles, np.deg2rad([30, 45, 60]), atol=1e-12)
    assert rot.rot_z(np.linspace(0, np.pi, 5)).shape == (5, 3, 3)


def test_quickstart_names_the_runtime_dependencies_and_test_extras() -> None:
    pyproject = (ROOT / "pyproject.toml").read_text()  # (no tomllib on Python 3.10)

    def names(key: str) -> set[str]:
        found = re.search(rf"^{key} = \[(.*?)^\]", pyproject, re.M | re.S)
        assert found is not None, key
        return {re.split(r"[<>=!~\[ ]", dep)[0]
                for dep in re.findall(r'^\s*"([^"]+)"', found.group(1), re.M)}

    assert names("dependencies") == {"numpy", "scipy", "matplotlib"}
    assert "numpy, scipy and matplotlib are its only runtime" in flat("quickstart")
    extra = names("test")
    # the page's words for the packages of the test extra (the list used to stop at sympy)
    named = {"pytest": "pytest", "hypothesis": "hypothesis", "pin": "Pinocchio",
             "example-robot-data-loaders": "example-robot-data", "filterpy": "filterpy",
             "networkx": "networkx", "sympy": "sympy", "ruckig": "ruckig",
             "toppra": "toppra", "nbclient": "notebook runner", "viser": "viewer",
             "playwright": "playwright", "build": "build", "twine": "twine"}
    page = flat("quickstart")
    for package, word in named.items():
        assert package in extra, package
        assert word in page, word
    assert "Chromium" in page  # the browser tests need it from the operating system


def test_quickstart_lists_every_tour_chapter() -> None:
    from robotik.tour import CHAPTERS

    page = flat("quickstart")
    words = {"rotations": "Euler angles", "transforms": "rotations", "dh": "DH table",
             "ik": "inverse-kinematics solutions", "jacobians": "Jacobian",
             "dynamics": "inverse-dynamics torques", "motion": "drive sizing",
             "parallel": "Stewart platform", "kalman": "Kalman filter",
             "mobile": "planned path"}
    assert set(words) == set(CHAPTERS)
    for word in words.values():
        assert word in page, word


# --- conventions, rotations, name mapping ------------------------------------------------

def test_degrees_keyword_is_documented_where_radians_are() -> None:
    # conventions.md said degrees appear "only through np.deg2rad and np.degrees" and
    # coming_from.md "radians only", but rot_x, the Euler and axis-angle functions take
    # degrees=True
    import robotik.rotations as rot

    assert "`degrees=True`" in flat("conventions")
    assert "radians only" not in flat("coming_from")
    np.testing.assert_allclose(rot.rot_x(30.0, degrees=True), rot.rot_x(np.deg2rad(30.0)))
    R = rot.matrix_from_euler([300.0, 45.0, 200.0], "ZYZ", extrinsic=False, degrees=True)
    np.testing.assert_allclose(
        rot.euler_from_matrix(R, "ZYZ", extrinsic=False, degrees=True), [-60, 45, -160],
        atol=1e-9)
    for name in ("rot_x", "rot_y", "rot_z", "matrix_from_euler", "euler_from_matrix",
                 "quaternion_from_euler", "euler_from_quaternion", "matrix_from_axis_angle",
                 "quaternion_from_axis_angle", "axis_angle_from_matrix",
                 "axis_angle_from_quaternion"):
        assert "degrees" in inspect.signature(getattr(rot, name)).parameters, name
    # what rotations.md says takes radians only
    assert "radians only" in flat("rotations")
    for name in ("matrix_from_rotation_vector", "euler_rate_matrix"):
        assert "degrees" not in inspect.signature(getattr(rot, name)).parameters, name


def test_scipy_rotvec_maps_to_matrix_from_rotation_vector() -> None:
    from scipy.spatial.transform import Rotation

    import robotik.rotations as rot

    assert "| `Rotation.from_rotvec(v).as_matrix()` | `matrix_from_rotation_vector(v)`" \
        in text("coming_from")
    v = np.array([0.3, -1.2, 0.7])
    np.testing.assert_allclose(rot.matrix_from_rotation_vector(v),
                               Rotation.from_rotvec(v).as_matrix(), atol=1e-15)


def test_name_mapping_states_the_wrench_order_of_tcp_force_torques() -> None:
    # MR's Ftip is [moment; force] in the tool frame; robotik's f_tcp is [force; moment]
    # world-aligned: a force along world z at the TCP gives J[:3].T f, not J[3:].T f
    from robotik.models import irb1100

    assert "robotik's `f_tcp` is `[force; moment]`, world-aligned" in text("coming_from")
    robot = irb1100()
    q = np.deg2rad([20, 10, -30, 40, 50, 60])
    f = np.array([0.0, 0.0, -20.0, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(robot.tcp_force_torques(q, f), robot.jacobian(q)[:3].T @ f[:3],
                               atol=1e-12)


# --- DH page (no docs test of its own) ---------------------------------------------------

def printed_comment(block: str) -> list[str]:
    """The ``# [...`` comment lines of a block: the output it quotes."""
    return [line[2:] for line in block.splitlines() if re.match(r"# +\[", line)]


def test_dh_blocks_print_what_their_comments_say() -> None:
    code = blocks("dh")
    assert "Signatures, not a script" in code[4]  # the last block is not meant to run
    namespace: dict[str, Any] = {}
    printed = [run(block, namespace, f"dh.md block {i}") for i, block in enumerate(code[:4])]
    assert printed[0].splitlines()[:4] == printed_comment(code[0])
    assert printed[0].splitlines()[4] == "(5, 4, 4)"
    assert printed[2].splitlines() == printed_comment(code[2])
    # the text block after it is print(robot), with "..." for the rows left out
    (shown,) = re.findall(r"```text\n(SerialRobot .*?)```", text("dh"), flags=re.S)
    pattern = "".join("(?:.*\n)*?" if line.strip() == "..." else re.escape(line) + "\n"
                        for line in shown.splitlines())
    assert re.fullmatch(pattern, printed[1]), printed[1]
    sym = namespace["T"]  # block 3 leaves the sympy transform of the planar arm
    assert str(sym[0, 3]) == "0.5*cos(q1) + 0.25*cos(q1 + q2)"
    assert "T[0, 3]   # 0.5*cos(q1) + 0.25*cos(q1 + q2)" in code[3]


def test_dh_quoted_flange_positions_are_current() -> None:
    from robotik.models import irb1100

    page = flat("dh")
    for variant in ("0.58", "0.475"):
        mm = irb1100(variant).forward_kinematics(np.zeros(6))[:3, 3] * 1000
        assert f"({mm[0]:.0f}, {abs(mm[1]):.0f}, {mm[2]:.0f}) mm" in page
    robot = irb1100("0.58")
    q = np.deg2rad([20, 10, -30, 40, 50, 60])
    x, y, z = robot.forward_kinematics(q)[:3, 3] * 1000
    assert f"flange is at ({x:.2f}, {y:.2f}, {z:.2f}) mm, within all joint ranges" in page
    assert robot.within_limits(q)


# --- numbers quoted in prose ---------------------------------------------------------------

def test_ik_batch_solve_rate_is_the_one_quoted() -> None:
    # the comment said "about 0.998"; the block solves all 1000 targets
    (block,) = [b for b in blocks("inverse_kinematics") if "from example_robot_data" in b]
    assert "result.success.mean()     # 1.0: all 1000 targets solved" in block
    namespace: dict[str, Any] = {"np": np}
    run(block, namespace, "inverse_kinematics.md UR5 block")
    assert namespace["result"].success.mean() == 1.0
    assert "UR5 100 %" in flat("inverse_kinematics")


def test_feedforward_example_numbers_are_the_quoted_ones() -> None:
    # dynamics.md said "under 1 mm with feed-forward"; the example prints 1.01 mm
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        runpy.run_path(str(ROOT / "examples" / "dynamics_feedforward.py"), run_name="__main__")
    errors = {label.strip(): float(value) for label, value in
              re.findall(r"^ +(PD[^\n]*?) +max error +([\d.]+) mm", out.getvalue(), flags=re.M)}
    pd_only, with_ff = errors["PD only"], errors["PD + feed-forward"]
    assert f"about {pd_only:.0f} mm maximum error with PD alone, about {with_ff:.0f} mm with " \
        "feed-forward" in flat("dynamics")
    assert with_ff < pd_only / 10


def test_singularity_record_is_shown_as_its_repr() -> None:
    from robotik.models import irb1100

    (line,) = [line for line in text("velocity_kinematics").splitlines()
               if line.startswith("# [Singularity(")]
    shown = line[2:]
    actual = repr(irb1100().singularities(np.deg2rad([20, 10, -30, 40, 0, 60])))
    head, tail = shown.split("...")
    assert actual.startswith(head) and actual.endswith(tail), actual


def test_gallery_says_which_plot_function_takes_figure_instead_of_ax() -> None:
    import robotik.plotting as plotting

    names = [n for n in plotting.__all__ if n.startswith(("plot_", "animate_"))]
    without_ax = [n for n in names
                  if "ax" not in inspect.signature(getattr(plotting, n)).parameters]
    assert without_ax == ["plot_configurations"]
    assert "figure" in inspect.signature(plotting.plot_configurations).parameters
    assert "`plot_configurations`, which draws one panel per solution, takes `figure=`" \
        in flat("gallery")


# --- exercises page (no docs test of its own) ----------------------------------------------

def student_with(chapter: str, **functions: Any) -> ModuleType:
    solution = importlib.import_module(f"robotik.exercises.{chapter}.solution.{chapter}")
    student = ModuleType(f"student_{chapter}")
    student.__dict__.update({k: v for k, v in vars(solution).items() if not k.startswith("__")})
    student.__dict__.update(functions)
    return student


def test_exercises_sample_feedback_is_the_graders_message() -> None:
    # the page quoted "rotations differ by 79.3 deg" for a transposed answer; the grader
    # of the printed task says 163 deg
    from robotik.exercises import get_chapter

    chapter = get_chapter("rotations")
    grader = importlib.import_module(chapter.grader)
    solution = student_with("rotations")
    transposed = student_with("rotations", rotation_from_axes=lambda x1, y1, z1: (
        solution.rotation_from_axes(x1, y1, z1).T))
    grader.test_ex1_rotation_from_axes(solution, chapter.make_variant(None))
    with pytest.raises(AssertionError) as info:
        grader.test_ex1_rotation_from_axes(transposed, chapter.make_variant(None))
    message = " ".join(str(info.value).split())
    angle = re.search(r"rotations differ by (\S+) deg", message)
    assert angle is not None
    page = flat("exercises")
    assert f"AssertionError: rotations differ by {angle.group(1)} deg" in page
    assert "likely mistake: R is the transpose (the inverse) of the expected rotation" in message
    quoted = page.split("AssertionError: ")[1].split(" ok ")[0]
    assert message.endswith(quoted), (message, quoted)


def test_exercises_grader_example_runs() -> None:
    # the example used rot without importing it
    (block,) = blocks("exercises")
    namespace: dict[str, Any] = {}
    run(block, namespace, "exercises.md block")
    rot = namespace["rot"]
    right = ModuleType("right")
    right.my_rotation = lambda: rot.rot_z(0.3) @ rot.rot_x(0.2)  # type: ignore[attr-defined]
    namespace["test_my_exercise"](right)
    wrong = ModuleType("wrong")
    wrong.my_rotation = lambda: rot.rot_x(0.2) @ rot.rot_z(0.3)  # type: ignore[attr-defined]
    with pytest.raises(AssertionError, match="the product in the wrong order"):
        namespace["test_my_exercise"](wrong)


# --- teach pendant (viewer.md; its docs test checks only the screenshots) -------------------

def test_teach_blocks_run_and_show_the_quoted_readout() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    code = [b for b in blocks("viewer") if "pendant" in b]
    assert len(code) == 2
    namespace: dict[str, Any] = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # plt.show() on the Agg backend
        try:
            run(code[0], namespace, "viewer.md teach block")
            pendant = namespace["pendant"]
            lines = code[1].splitlines()
            run(lines[0], namespace, "viewer.md slider")
            quoted = lines[1].split("# ")[1]
            assert repr(pendant.readout["singularity"]) == quoted
            run("\n".join(lines[2:]), namespace, "viewer.md rest")
            assert pendant.readout["within_limits"].all()
        finally:
            plt.close("all")
