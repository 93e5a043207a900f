"""blocksim.animate and blocksim.Animation: a short run of the chapter-5 cobot and of the arm
experiment E-2.6 drawn to .html, .mp4 and .gif and inline; the declared <animation> and its
overrides; the errors; Ctrl-C during a render."""
import html
import json
import os
import pathlib
import re
import shutil
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import blocksim

# The viewer's JSON writes coordinates with 7 significant digits: a point of the workspace
# (|x| < 2 m) is within 2e-6 m of the value it was written from.
JSON_TOL = 2e-6


@pytest.fixture(scope="module")
def source_dir():
    return pathlib.Path(os.environ.get("BLOCKSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


def without_animations(text):
    """A diagram's text without its <animation> elements: the tests below declare their own."""
    return re.sub(r"\n[ \t]*<animation [^>]*/>", "", text)


@pytest.fixture(scope="module")
def undeclared(source_dir, tmp_path_factory):
    """load(folder, name): a copy of an experiment without its <animation> declarations, its
    subsystems found in the experiment's folder."""
    work = tmp_path_factory.mktemp("undeclared")

    def load(folder, name):
        src = source_dir / "diagrams" / folder
        p = work / name
        p.write_text(without_animations((src / name).read_text()))
        return blocksim.load(str(p), include_path=str(src))
    return load


@pytest.fixture(scope="module")
def line(undeclared):
    """E-5.3 (straight line, free resize) for its first second: 101 rows at 0.01 s."""
    return undeclared("cobot", "exp_5_3_line_free_resize.xml").run(t_end=1)


@pytest.fixture(scope="module")
def arm(undeclared):
    """E-2.6 (joint quintic of the KR 125) for its first 1.5 s (the move starts at 0.5 s)."""
    return undeclared("arm", "exp_2_6_joint_quintic.xml").run(t_end=1.5)


def need(tool):
    if shutil.which(tool) is None:
        pytest.skip(f"{tool} not installed")


def three_installed():
    return os.path.exists("/usr/share/javascript/three/three.min.js") or os.path.exists(
        "/usr/share/javascript/three/build/three.min.js")


def need_three():
    if not three_installed():
        pytest.skip("libjs-three not installed")


def video_frames(path):
    """The frames ffprobe decodes from a video file."""
    out = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                          "-show_entries", "stream=nb_read_frames,width,height", "-of", "json",
                          str(path)], check=True, capture_output=True, text=True).stdout
    s = json.loads(out)["streams"][0]
    return int(s["nb_read_frames"]), (s["width"], s["height"])


def page_json(page):
    """The animation JSON inside a viewer page."""
    m = re.search(r'<script type="application/json" id="blocksim-animation">(.*?)</script>', page,
                  re.S)
    assert m, "no animation JSON in the page"
    return json.loads(m.group(1))


def marker(anim, frame, role):
    """(x, y, z) of the marker `role` in frame `frame` of the viewer JSON."""
    index = [i for i, m in enumerate(anim["markers"]) if m["role"] == role]
    assert len(index) == 1, role
    for entry in anim["frames"][frame]["markers"]:
        if entry[0] == index[0]:
            return np.array(entry[1:4], dtype=float)
    raise AssertionError(f"no marker {role} in frame {frame}")


# ---- cobot ----------------------------------------------------------------------------------

def test_cobot_html_file(line, tmp_path):
    need_three()
    out = tmp_path / "line.html"
    got = blocksim.animate(line, kind="cobot", file=out, fps=10)
    assert got == str(out)
    assert (tmp_path / "three.min.js").exists()
    anim = page_json(out.read_text())
    # 1 s at 10 fps, speed 1: t = 0, 0.1, ..., 1.0
    assert len(anim["frames"]) == 11
    assert anim["kind"] == "cobot" and anim["fps"] == 10
    # The last frame is at t = 1, a logged row: wheel 1's contact point is (x1, y1) of the log.
    assert anim["frames"][-1]["t"] == pytest.approx(1.0, abs=1e-12)
    p = marker(anim, -1, "contact_1")
    assert abs(p[0] - line["x1"][-1]) < JSON_TOL and abs(p[1] - line["y1"][-1]) < JSON_TOL
    c = marker(anim, -1, "centre")
    assert abs(c[0] - line["X"][-1]) < JSON_TOL and abs(c[1] - line["Y"][-1]) < JSON_TOL


def test_cobot_mp4_frame_count(line, tmp_path):
    need("ffmpeg")
    need("ffprobe")
    out = tmp_path / "line.mp4"
    assert blocksim.animate(line, kind="cobot", file=str(out), fps=10, speed=0.5,
                            size=(320, 180)) == str(out)
    # duration * fps / speed + 1 = 1 * 10 / 0.5 + 1
    assert video_frames(out) == (21, (320, 180))
    assert sorted(os.listdir(tmp_path)) == ["line.mp4"]  # no temporary file left


def test_cobot_gif(line, tmp_path):
    need("ffmpeg")
    need("ffprobe")
    out = tmp_path / "line.gif"
    a = blocksim.animate(line, kind="cobot", fps=5, size="160x90")
    assert a.frames == 6
    assert a.save(out) == str(out)
    assert out.read_bytes()[:6] in (b"GIF87a", b"GIF89a")
    assert video_frames(out) == (6, (160, 90))


def test_animation_object(line):
    a = blocksim.animate(line, kind="cobot", fps=10, speed=2, trail=0.5, size=(640, 360))
    assert isinstance(a, blocksim.Animation)
    assert (a.id, a.kind, a.fps, a.speed, a.trail, a.size) == ("cobot", "cobot", 10.0, 2.0, 0.5,
                                                               (640, 360))
    assert a.frames == 6  # 1 s * 10 fps / speed 2 + 1
    assert repr(a) == "<blocksim.Animation 'cobot' (cobot): 6 frames, 10 fps, speed 2, 640x360>"


def test_repr_html_is_the_standalone_page_in_an_iframe(line):
    need_three()
    a = blocksim.animate(line, kind="cobot", fps=10, size=(640, 360))
    page = a.html()
    # Self-contained: three.js is inside the page, no script or stylesheet is loaded.
    assert page.startswith("<!DOCTYPE html>")
    assert not re.search(r"<script[^>]*\bsrc=", page) and "<link rel=\"stylesheet\"" not in page
    assert "THREE" in page
    assert len(page_json(page)["frames"]) == 11
    frag = a._repr_html_()
    m = re.fullmatch(r'<iframe srcdoc="([^"]*)" ([^>]*)></iframe>', frag, re.S)
    assert m, frag[:200]
    assert html.unescape(m.group(1)) == page
    attrs = m.group(2)
    assert 'width="640" height="360"' in attrs
    assert "aspect-ratio: 640 / 360" in attrs and "60vh" in attrs
    assert 'sandbox="allow-scripts"' in attrs


# ---- arm --------------------------------------------------------------------------------------

def test_arm_html(arm, tmp_path):
    need_three()
    out = tmp_path / "arm.html"
    a = blocksim.animate(arm, kind="arm", fps=4)
    assert a.frames == 7  # 1.5 s * 4 fps + 1
    assert a.save(out) == str(out)
    anim = page_json(out.read_text())
    assert anim["kind"] == "arm" and anim["view"]["kind"] == "perspective"
    assert len(anim["frames"]) == 7
    # The drawn TCP at t = 1.5 (a logged row) is the TCP the run logged (p = FK of q, DhChain fk).
    tcp = marker(anim, -1, "tcp")
    assert np.abs(tcp - arm["p"][-1]).max() < JSON_TOL
    assert np.abs(arm["p"][-1] - arm["p"][0]).max() > 0.01  # the arm has moved by then


def test_arm_mp4(arm, tmp_path):
    need("ffmpeg")
    need("ffprobe")
    out = tmp_path / "arm.mp4"
    blocksim.animate(arm, kind="arm", file=out, fps=4, size=(320, 240))
    assert video_frames(out) == (7, (320, 240))


# ---- declared <animation> ---------------------------------------------------------------------

DECLARED = ('  <animation id="anim_5_3" kind="cobot" fps="5" trail="0.5" size="320x180"/>\n'
            '  <animation id="anim_5_3_slow" kind="cobot" fps="5" speed="0.25"/>\n')


@pytest.fixture(scope="module")
def declared(source_dir, tmp_path_factory):
    """E-5.3 with two <animation> declarations (a copy; its subsystems from the include path)."""
    cobot = source_dir / "diagrams" / "cobot"
    text = without_animations((cobot / "exp_5_3_line_free_resize.xml").read_text())
    text = text.replace("</diagram>", DECLARED + "</diagram>")
    p = tmp_path_factory.mktemp("declared") / "exp_5_3_declared.xml"
    p.write_text(text)
    line_no = text.splitlines().index(DECLARED.splitlines()[0]) + 1
    return blocksim.load(str(p), include_path=str(cobot)).run(t_end=1), str(p), line_no


def test_declared_animation_is_the_default(declared):
    r, _, _ = declared
    a = blocksim.animate(r)
    assert (a.id, a.kind, a.fps, a.speed, a.trail, a.size) == ("anim_5_3", "cobot", 5.0, 1.0,
                                                               0.5, (320, 180))
    assert blocksim.animate(r, kind="cobot").id == "anim_5_3"  # the first of its kind
    b = blocksim.animate(r, id="anim_5_3_slow")
    assert (b.fps, b.speed, b.frames) == (5.0, 0.25, 21)
    # Keyword attributes override the declared ones; None goes back to the default.
    c = blocksim.animate(r, fps=10, trail=None, size=(640, 360))
    assert (c.id, c.fps, c.trail, c.size, c.frames) == ("anim_5_3", 10.0, None, (640, 360), 11)
    # kind="arm" on a diagram that declares only cobots: the arm defaults, and this diagram
    # has no DhChain.
    with pytest.raises(blocksim.DiagramError, match="no DhChain block"):
        blocksim.animate(r, kind="arm")


def test_declared_animation_errors(declared):
    r, path, line_no = declared
    with pytest.raises(ValueError, match=r"declares no <animation id='anim_53'>; did you mean "
                                         r"'anim_5_3'"):
        blocksim.animate(r, id="anim_53")
    with pytest.raises(ValueError, match=rf"{re.escape(path)}:{line_no}: animation 'anim_5_3' "
                                         r"is a cobot animation"):
        blocksim.animate(r, id="anim_5_3", kind="arm")
    # An override's problem is located at the declaration, with the call that changed it.
    with pytest.raises(blocksim.DiagramError) as e:
        blocksim.animate(r, l="l_hat")
    msg = str(e.value)
    assert msg.startswith(f"{path}:{line_no} with blocksim.animate(l=...): animation 'anim_5_3' "
                          "(cobot): attribute 'l': the run logs no column 'l_hat'"), msg


def test_undeclared_needs_a_kind(line):
    with pytest.raises(ValueError, match=r"exp_5_3_line_free_resize\.xml declares no <animation>: "
                                         r"give the kind"):
        blocksim.animate(line)
    with pytest.raises(ValueError, match=r"kind=\.\.\.\): expected \"cobot\" or \"arm\", got "
                                         r"'robot'"):
        blocksim.animate(line, kind="robot")


# ---- errors -----------------------------------------------------------------------------------

def test_missing_column_names_it(line):
    with pytest.raises(ValueError) as e:
        blocksim.animate(line, kind="cobot", X="X_hat")
    assert isinstance(e.value, blocksim.DiagramError)
    msg = str(e.value)
    assert msg.startswith("blocksim.animate(kind='cobot', X=...): animation 'cobot' (cobot): "
                          "attribute 'X': the run logs no column 'X_hat'"), msg
    assert "logged columns: t, s, U, X" in msg
    # Every problem of the animation in one message.
    with pytest.raises(blocksim.DiagramError, match=r"(?s)column 'Xq'.*column 'phi_w'"):
        blocksim.animate(line, kind="cobot", X="Xq", phi="phi_w")


def test_arm_without_joint_angles(line):
    # The cobot run has neither a DhChain nor joint angles.
    with pytest.raises(blocksim.DiagramError, match="no DhChain block to draw the arm with"):
        blocksim.animate(line, kind="arm")


def test_bad_values(line):
    with pytest.raises(blocksim.DiagramError, match=r"fps must be a number > 0, found '0'"):
        blocksim.animate(line, kind="cobot", fps=0)
    with pytest.raises(blocksim.DiagramError, match=r"unknown attribute 'colour'"):
        blocksim.animate(line, kind="cobot", colour="red")
    with pytest.raises(blocksim.DiagramError, match=r"attribute 'phi' has 2 entries, expected 3"):
        blocksim.animate(line, kind="cobot", phi=["phi1", "phi2"])
    with pytest.raises(TypeError, match=r"animate\(fps=\.\.\.\): expected a column name, a number"):
        blocksim.animate(line, kind="cobot", fps={"a": 1})
    with pytest.raises(TypeError, match=r"animate\(result=\.\.\.\): expected a blocksim\.Result"):
        blocksim.animate("run.csv", kind="cobot")


def test_frame_count_is_not_drawn_to_be_known(line):
    # 10^12 frames: counted, not built (drawing them is refused or interrupted later).
    a = blocksim.animate(line, kind="cobot", fps=1e6, speed=1e-6)
    assert a.frames == 10**12 + 1


def test_list_and_constant_entries(line):
    need_three()
    # Three steering angles, one a constant: wheel 3's segment is then along the x axis.
    a = blocksim.animate(line, kind="cobot", fps=10, phi=["phi1", "phi2", 0])
    anim = page_json(a.html())
    roles = [m["role"] for m in anim["lines"]]
    k = roles.index("wheel_3")
    pts = [e[1] for e in anim["frames"][-1]["lines"] if e[0] == k][0]
    assert abs(pts[1] - pts[4]) < JSON_TOL and abs(pts[0] - pts[3]) > 0.01


def test_bad_extension_writes_nothing(line, tmp_path):
    out = tmp_path / "line.png"
    with pytest.raises(ValueError, match=r"line\.png: an animation is written as \.mp4, \.gif or "
                                         r"\.html, got '\.png'"):
        blocksim.animate(line, kind="cobot", file=out)
    assert os.listdir(tmp_path) == []


def test_unwritable_directory_names_the_file(line, tmp_path):
    need_three()
    out = tmp_path / "no" / "such" / "line.html"
    with pytest.raises(RuntimeError) as e:
        blocksim.animate(line, kind="cobot", fps=5, file=out)
    assert str(e.value) == f"cannot write '{out}': there is no directory '{out.parent}'"
    assert not (tmp_path / "no").exists()


# ---- Ctrl-C -----------------------------------------------------------------------------------

def test_keyboard_interrupt_leaves_no_file(undeclared, tmp_path):
    need("ffmpeg")
    r = undeclared("cobot", "exp_5_3_line_free_resize.xml").run()
    out = tmp_path / "long.mp4"
    out.write_bytes(b"an older file")
    # The whole 2 s run at 30 fps, speed 0.1: 601 frames, several seconds of drawing.
    a = blocksim.animate(r, kind="cobot", fps=30, speed=0.1, size=(640, 360))
    assert a.frames == 601
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            a.save(out)
    finally:
        timer.cancel()
    elapsed = time.monotonic() - start
    assert out.read_bytes() == b"an older file"  # the older file as it was
    assert os.listdir(tmp_path) == ["long.mp4"], os.listdir(tmp_path)  # no partial file
    print(f"interrupted after {elapsed:.2f} s")


def test_other_threads_run_while_it_draws(line, tmp_path):
    need("ffmpeg")
    # The GIL is released while a video is drawn: a Python thread keeps counting meanwhile.
    a = blocksim.animate(line, kind="cobot", fps=60, speed=0.5, size=(640, 360))
    assert a.frames == 121
    ticks = [0]
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    try:
        time.sleep(0.05)
        before = ticks[0]
        start = time.monotonic()
        a.save(tmp_path / "line.mp4")
        elapsed = time.monotonic() - start
        during = ticks[0] - before
    finally:
        done.set()
        t.join()
    # At most one tick per millisecond; with the GIL held by the drawing there would be none.
    # A tenth of that leaves room for a busy machine.
    assert elapsed > 0.1 and during >= 0.1 * elapsed * 1000, (during, elapsed)
