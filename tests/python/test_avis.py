"""The Python module against the avis command: the same view gives the same arrays as the CLI's
files (PFM colour, --alpha, --ids, --depth, --shadow-mask, --areas, check --json), bad input gives
avis.Error with the CLI's message. Runs under pytest or alone (python3 test_avis.py); ctest runs it
with PYTHONPATH set to the build tree's python/ and AVIS_BINARY naming the avis binary."""
import json
import math
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

import avis

AVIS = os.environ.get("AVIS_BINARY", "avis")
README = os.environ.get("AVIS_README", os.path.join(os.path.dirname(__file__), "..", "..", "README.md"))
TMP = tempfile.mkdtemp(prefix="avis_python_")

# A cube, a triangle piercing it, a quad floor it casts a shadow on, a non-planar quad.
VERTICES = np.array([
    [-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1], [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1],
    [-2, -1.5, 0], [2, -0.5, 0.5], [0, 2, 2.5],
    [-4, -1.2, -4], [4, -1.2, -4], [4, -1.2, 4], [-4, -1.2, 4],
    [1.5, -1, -1], [3, -1, -1.5], [3, 1, -1], [1.5, 1.2, -1],
], dtype=np.float64)
FACES = [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [2, 3, 7, 6], [1, 2, 6, 5], [0, 4, 7, 3],
         [8, 9, 10], [11, 14, 13, 12], [15, 16, 17, 18]]
VIEW = dict(size=(40, 30), eye=(4.5, 3.5, 6), target=(0, 0, 0), lights=[(3, 6, 4)])
CLI_VIEW = ["--size", "40x30", "--eye", "4.5,3.5,6", "--target", "0,0,0", "--light", "3,6,4"]


def write_off(path):
    with open(path, "w") as f:
        f.write(f"OFF\n{len(VERTICES)} {len(FACES)} 0\n")
        for v in VERTICES:
            f.write(" ".join(repr(float(x)) for x in v) + "\n")
        for face in FACES:
            f.write(f"{len(face)} " + " ".join(map(str, face)) + "\n")
    return path


MESH = write_off(os.path.join(TMP, "scene.off"))


def read_pfm(path):
    with open(path, "rb") as f:
        kind = f.readline().strip()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        assert scale < 0, "little-endian PFM"
        c = 3 if kind == b"PF" else 1
        data = np.frombuffer(f.read(), dtype="<f4").reshape(h, w, c)[::-1]  # rows bottom to top
    return data if c == 3 else data[:, :, 0]


def cli(*args, check=True):
    r = subprocess.run([AVIS, *args], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"avis {' '.join(args)}: exit {r.returncode}: {r.stderr}")
    return r


def cli_error(*args):
    r = cli(*args, check=False)
    assert r.returncode != 0
    line = r.stderr.strip()
    assert line.startswith("avis: error: "), line
    return line[len("avis: error: "):]


def raises(fn, **kw):
    try:
        fn(**kw)
    except avis.Error as e:
        return str(e)
    raise AssertionError(f"no avis.Error from {kw}")


def test_render_numpy_mesh_exact():
    r = avis.render(vertices=VERTICES, faces=FACES, aa="exact", shadows="volume", **VIEW)
    assert r["color"].shape == (30, 40, 3) and r["color"].dtype == np.float32
    for k in ("alpha", "depth", "shadow_mask"):
        assert r[k].shape == (30, 40) and r[k].dtype == np.float32, k
    assert r["ids"].shape == (30, 40) and r["ids"].dtype == np.int32
    a = r["alpha"]
    assert a.min() >= 0 and a.max() <= 1
    assert ((a > 0) & (a < 1)).any(), "exact coverage gives fractional alpha at edges"
    assert set(np.unique(r["ids"])) <= set(range(-1, len(FACES)))
    assert (r["shadow_mask"] > 0).any() and (r["shadow_mask"] <= a + 1e-6).all()
    assert "--eye" in r["camera"]


def test_sampled_depth_and_ids_agree():
    r = avis.render(vertices=VERTICES, faces=np.array(FACES[6:7]), size=(40, 30), eye=(0, 0, 5), target=(0, 0, 0))
    ids, depth = r["ids"], r["depth"]
    assert ((ids >= 0) == np.isfinite(depth)).all()
    assert (ids >= 0).sum() > 50
    seen = depth[np.isfinite(depth)]
    # the triangle spans z from 0 to 2.5 seen from z = 5 along -z: depths 2.5 .. 5
    assert seen.min() >= 2.5 - 1e-5 and seen.max() <= 5 + 1e-5


def test_same_as_cli_files():
    for aa, algo in (("exact", None), ("ssaa:2", "bsp"), ("none", "scanline")):
        out = {k: os.path.join(TMP, f"{k}.pfm") for k in ("color", "alpha", "ids", "depth", "shadow")}
        args = ["render", MESH, *CLI_VIEW, "--aa", aa, "--shadows", "volume", "-q", "-o", out["color"], "--alpha",
                out["alpha"], "--ids", out["ids"], "--depth", out["depth"], "--shadow-mask", out["shadow"]]
        if algo:
            args += ["--algo", algo]
        cli(*args)
        for r in (avis.render(MESH, aa=aa, algo=algo, shadows="volume", **VIEW),
                  avis.render(vertices=VERTICES, faces=FACES, aa=aa, algo=algo, shadows="volume", **VIEW)):
            assert np.array_equal(r["color"], read_pfm(out["color"])), aa
            assert np.array_equal(r["alpha"], read_pfm(out["alpha"])), aa
            assert np.array_equal(r["ids"], read_pfm(out["ids"]).astype(np.int32)), aa
            assert np.array_equal(r["depth"], read_pfm(out["depth"])), aa
            assert np.array_equal(r["shadow_mask"], read_pfm(out["shadow"])), aa


def test_visible_map_same_as_cli_areas():
    csv = os.path.join(TMP, "areas.csv")
    cli("render", MESH, *CLI_VIEW, "--aa", "exact", "-q", "-o", os.path.join(TMP, "m.png"), "--areas", csv)
    lines = open(csv).read().split("\n")
    assert lines[0] == "id,visible_area_px2"
    cli_area = np.array([float(l.split(",")[1]) for l in lines[1:] if l])
    vm = avis.visible_map(MESH, **VIEW)
    assert vm["width"] == 40 and vm["height"] == 30
    assert np.array_equal(vm["area"], cli_area)
    assert (cli_area > 0).sum() >= 3 and (cli_area == 0).any()
    # The regions add up to the per-id areas, and their polygons have the regions' areas.
    per_id = np.zeros_like(vm["area"])
    np.add.at(per_id, vm["id"], vm["region_area"])
    assert np.allclose(per_id, vm["area"], rtol=0, atol=1e-9)
    pts, off = vm["points"], vm["offsets"]
    assert off[0] == 0 and off[-1] == len(pts) and len(off) == len(vm["id"]) + 1
    for r in range(0, len(vm["id"]), 7):
        p = pts[off[r]:off[r + 1]]
        x, y = p[:, 0], p[:, 1]
        shoelace = 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
        assert abs(shoelace - vm["region_area"][r]) < 1e-9
        assert (x >= vm["x"][r] - 1e-9).all() and (x <= vm["x"][r] + 1 + 1e-9).all()


def test_check_same_as_cli():
    js = os.path.join(TMP, "check.json")
    cli("check", MESH, "--size", "32x24", "--eye", "4.5,3.5,6", "--target", "0,0,0", "-q", "--json", js)
    want = json.load(open(js))
    got = avis.check(MESH, size=(32, 24), eye=(4.5, 3.5, 6), target=(0, 0, 0))
    assert got["pass"] is True and want["pass"] is True
    assert [a["name"] for a in got["algorithms"]] == [a["name"] for a in want["algorithms"]]
    for g, w in zip(got["algorithms"], want["algorithms"]):
        assert (g["differing"], g["ties"], g["real"]) == (w["differing"], w["ties"], w["real"]), g["name"]
    assert got["camera"] == want["camera"] and got["facets"] == want["facets"]


def test_load_and_demo():
    s = avis.load(MESH)
    assert s.faces == len(FACES) and s.facets == len(FACES) + 1  # the non-planar quad: two triangles
    assert s.max_id == len(FACES) - 1
    d = avis.render(size=(32, 24))  # the demo scene
    assert d["alpha"].sum() > 100
    assert avis.render(avis.demo(), size=(32, 24))["ids"].tolist() == d["ids"].tolist()
    # The demo's floor is textured: every filter keeps the ids.
    for f in ("none", "bilinear", "mipmap", "ripmap", "sat", "exact"):
        assert avis.render(size=(32, 24), texture_filter=f)["ids"].tolist() == d["ids"].tolist()


def test_errors_have_the_cli_messages():
    assert raises(avis.render, aa="bogus") == cli_error("render", "--aa", "bogus")
    assert raises(avis.render, shading="toon") == cli_error("render", "--shading", "toon")
    assert raises(avis.render, texture_filter="trilinear") == cli_error("render", "--texture-filter", "trilinear")
    assert raises(avis.render, eye=(0, float("nan"), 1)) == cli_error("render", "--eye", "0,nan,1")
    assert raises(avis.render, size=(0, 10)) == cli_error("render", "--size", "0x10")
    assert raises(avis.render, algo="tiles") == cli_error("render", "--algo", "tiles")
    missing = os.path.join(TMP, "missing.off")
    assert raises(avis.render, scene=missing) == cli_error("render", missing)
    bad = os.path.join(TMP, "bad.off")
    open(bad, "w").write("OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n")
    assert raises(avis.load, path=bad) == cli_error("render", bad)
    assert "--eye" in raises(avis.render, eye=(1, 2))
    assert "unexpected keyword argument 'colour'" in raises(avis.render, colour=1)


def test_bad_arrays():
    tri = np.array([[0, 1, 2]])
    assert "(n, 3)" in raises(avis.render, vertices=np.zeros((3, 2)), faces=tri)
    assert "(n, 3)" in raises(avis.render, vertices=np.zeros(9), faces=tri)
    assert "(n, 3)" in raises(avis.render, vertices="abc", faces=tri)
    nan = np.array([[0, 0, 0], [1, 0, 0], [0, np.nan, 0]])
    assert "vertex 2" in raises(avis.render, vertices=nan, faces=tri) and "not finite" in raises(avis.mesh, vertices=nan, faces=tri)
    inf = np.array([[0, 0, 0], [1, 0, 0], [0, np.inf, 0]])
    assert "not finite" in raises(avis.mesh, vertices=inf, faces=tri)
    v = np.eye(3)
    assert "out of range" in raises(avis.mesh, vertices=v, faces=np.array([[0, 1, 3]]))
    assert "out of range" in raises(avis.mesh, vertices=v, faces=[[0, 1, -1]])
    assert "out of range" in raises(avis.mesh, vertices=v, faces=[[0, 1, 2**70]])
    assert "integer" in raises(avis.mesh, vertices=v, faces=np.array([[0.0, 1.0, 2.0]]))
    assert "not an integer" in raises(avis.mesh, vertices=v, faces=[[0, 1, 2.0]])
    assert "at least 3" in raises(avis.mesh, vertices=v, faces=[[0, 1]])
    assert "expected" in raises(avis.mesh, vertices=v, faces=np.array([0, 1, 2]))
    assert "expected" in raises(avis.mesh, vertices=v, faces=[0, 1, 2])
    assert "both" in raises(avis.render, vertices=v)
    # NumPy integer indices and non-contiguous arrays are fine.
    s = avis.mesh(np.asfortranarray(v), [np.array([0, 1, 2], dtype=np.int64)])
    assert s.facets == 1 and s.faces == 1


def test_readme_python_example():
    text = open(README).read()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks, "README has a python example"
    for b in blocks:
        exec(compile(b, "README.md", "exec"), {})


if __name__ == "__main__":
    tests = [(n, f) for n, f in sorted(globals().items()) if n.startswith("test_") and callable(f)]
    for name, fn in tests:
        fn()
        print(f"{name}: ok")
    print(f"{len(tests)} tests passed")
