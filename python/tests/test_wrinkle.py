"""Tests of the Python module `wrinkle` (run by CTest with PYTHONPATH at the build's python/).

WRINKLE_CLI names the `wrinkle` executable of the same build.
"""
import json
import os
import resource
import subprocess
import tempfile
import unittest

import numpy as np

import wrinkle

TORUS = {"type": "torus", "major_radius": 1, "minor_radius": 0.4}
SPHERE = {"type": "sphere", "radius": 1.5}
WAVES = {"type": "waves", "amplitude": 0.02, "fu": 3, "fv": 2}
NOISE = {"type": "noise", "amplitude": 0.03, "frequency": 3, "octaves": 2, "seed": 4}
DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "data")


def random_uv(n, seed=1):
    rng = np.random.default_rng(seed)
    return rng.random(n), rng.random(n)


class AgreesWithCli(unittest.TestCase):
    def run_cli(self, surface, bump, u, v, method):
        text = "".join(f"{a!r} {b!r}\n" for a, b in zip(u.tolist(), v.tolist()))
        out = subprocess.run(
            [os.environ["WRINKLE_CLI"], "eval", "--surface", json.dumps(surface), "--bump", json.dumps(bump),
             "--method", method],
            input=text, capture_output=True, text=True, check=True).stdout
        return np.array([[float(x) for x in line.split()] for line in out.splitlines()])

    def test_bit_for_bit(self):
        u, v = random_uv(300)
        u[:2], v[:2] = 0.25, 0.0  # poles: the limit path too
        for surface, bump in [(TORUS, WAVES), (SPHERE, NOISE)]:
            for method in ["exact", "first-order", "surface-gradient", "finite-difference", "none"]:
                cli = self.run_cli(surface, bump, u, v, method)
                normals = wrinkle.normals(surface, bump, u, v, method=method)
                self.assertTrue(np.array_equal(cli[:, 3:], normals), f"{surface['type']} {method}")
                if method != "none":
                    points = wrinkle.displaced_points(surface, bump, u, v)
                    self.assertTrue(np.array_equal(cli[:, :3], points), f"{surface['type']} {method} points")


    def test_subdivision_faces_bit_for_bit(self):
        cube = {"type": "subdivision", "mesh": os.path.join(DATA, "cube.obj")}
        rng = np.random.default_rng(9)
        face = rng.integers(0, 6, 200)
        u, v = rng.random(200), rng.random(200)
        text = "".join(f"{f} {a!r} {b!r}\n" for f, a, b in zip(face.tolist(), u.tolist(), v.tolist()))
        out = subprocess.run([os.environ["WRINKLE_CLI"], "eval", "--surface", json.dumps(cube), "--bump",
                              json.dumps(WAVES)], input=text, capture_output=True, text=True, check=True).stdout
        cli = np.array([[float(x) for x in line.split()] for line in out.splitlines()])
        self.assertTrue(np.array_equal(cli[:, 3:], wrinkle.normals(cube, WAVES, u, v, face=face)))
        self.assertTrue(np.array_equal(cli[:, :3], wrinkle.displaced_points(cube, WAVES, u, v, face=face)))
        s = wrinkle.surface(cube)
        self.assertEqual((s.type, s.face_count), ("subdivision", 6))
        with self.assertRaises(ValueError) as e:
            wrinkle.normals(s, WAVES, u, v)
        self.assertIn("pass face=", str(e.exception))
        with self.assertRaises(ValueError) as e:
            wrinkle.normals(s, WAVES, u, v, face=face + 6)
        self.assertIn("out of range", str(e.exception))
        with self.assertRaises(ValueError):
            wrinkle.normals(s, WAVES, u, v, face=face.astype(float))
        # A value the library refuses in a later face's run is named as Python names it (the
        # batch functions leave the check to the library, which runs it on all threads).
        vv = v.copy()
        vv[150] = np.inf
        for fn in (wrinkle.normals, wrinkle.displaced_points, wrinkle.first_order_error_bound):
            with self.assertRaises(ValueError) as e:
                fn(s, WAVES, u, vv, face=face)
            self.assertEqual(str(e.exception), "v[150]: must be a finite number, got inf")


class Errors(unittest.TestCase):
    def test_bad_arrays(self):
        u, v = random_uv(10)
        cases = [
            (u.astype(np.float32), v, "dtype float32"),
            (u.reshape(2, 5), v.reshape(2, 5), "1-D"),
            (u, v[:9], "same length"),
            (np.arange(10), v, "dtype int64"),
            ("abc", v, "u:"),
        ]
        for a, b, text in cases:
            with self.assertRaises(ValueError) as e:
                wrinkle.normals(TORUS, WAVES, a, b)
            self.assertIn(text, str(e.exception))
        with self.assertRaises(ValueError):
            wrinkle.normals(TORUS, WAVES, u, v, method="blinn")
        with self.assertRaises(ValueError):
            wrinkle.angle_between(np.zeros((3, 2)), np.zeros((3, 2)))

    def test_bad_specs_name_the_field(self):
        cases = [
            ({"type": "sphere", "radius": -1}, "surface.radius"),
            ({"type": "sphere", "radius": float("nan")}, "surface.radius"),
            ({"type": "sphere"}, "surface.radius"),
            ({"type": "spheer", "radius": 1}, "surface.type"),
            ({"type": "torus", "major_radius": 1, "minor_radius": 2}, "surface.minor_radius"),
            ({"type": "sphere", "radius": "1"}, "surface.radius"),
            ({"type": "sphere", "radius": 1, "radious": 1}, "surface.radious"),
            ({"type": "bezier", "control_points": [[0, 0, 0]]}, "surface.control_points"),
        ]
        for spec, field in cases:
            with self.assertRaises(ValueError) as e:
                wrinkle.surface(spec)
            self.assertTrue(str(e.exception).startswith(field), str(e.exception))
        for spec, field in [({"type": "waves", "amplitude": 1, "fu": 1}, "bump.fv"),
                            ({"type": "gaussian", "amplitude": 1, "u0": 0, "v0": 0, "sigma": 0}, "bump.sigma"),
                            ({"type": "sum", "terms": [{"type": "waves"}]}, "bump.terms[0]")]:
            with self.assertRaises(ValueError) as e:
                wrinkle.bump(spec)
            self.assertTrue(str(e.exception).startswith(field), str(e.exception))
        with self.assertRaises(ValueError):
            wrinkle.surface(42)


class Functions(unittest.TestCase):
    def test_sample_frame_bump(self):
        u, v = random_uv(50, 2)
        s = wrinkle.sample(TORUS, u, v)
        f = wrinkle.frame(TORUS, u, v)
        n = np.cross(s["p_u"], s["p_v"])
        self.assertLess(np.abs(n / np.linalg.norm(n, axis=1)[:, None] - f["n"]).max(), 1e-15)
        psi = 2 * np.pi * v
        k = np.cos(psi) / (0.4 * (1 + 0.4 * np.cos(psi)))
        self.assertLess(np.abs(f["K"] - k).max(), 1e-12)
        self.assertFalse(f["degenerate"].any())
        self.assertTrue(wrinkle.frame(SPHERE, np.array([0.3]), np.array([0.0]))["degenerate"][0])
        b = wrinkle.bump_sample(WAVES, u, v)
        h = 1e-6
        fd = (wrinkle.bump_sample(WAVES, u + h, v)["d"] - wrinkle.bump_sample(WAVES, u - h, v)["d"]) / (2 * h)
        self.assertLess(np.abs(fd - b["d_u"]).max(), 1e-7 * np.abs(b["d_u"]).max())

    def test_bound_and_angles(self):
        u, v = random_uv(400, 3)
        s, b = wrinkle.surface(TORUS), wrinkle.bump(WAVES)
        err = wrinkle.angle_between(wrinkle.normals(s, b, u, v, "first-order"), wrinkle.normals(s, b, u, v))
        bound = wrinkle.first_order_error_bound(s, b, u, v)
        self.assertTrue((bound >= err).all())
        self.assertGreater(err.max(), 1e-4)
        self.assertEqual(s.type, "torus")
        self.assertEqual(s.domain, (0.0, 1.0, 0.0, 1.0))

    def test_accuracy_report(self):
        r = wrinkle.accuracy(TORUS, WAVES, grid=16)
        self.assertAlmostEqual(r["slope"], 2, delta=0.05)
        self.assertAlmostEqual(r["course_slope"], 1, delta=0.05)
        self.assertEqual(r["bound_violations"], 0)
        self.assertEqual(len(r["eps"]), 13)

    def test_docstrings_show_shapes(self):
        self.assertIn("(n, 3)", wrinkle.normals.__doc__)
        self.assertIn("radians", wrinkle.first_order_error_bound.__doc__)
        for name in ["surface", "bump", "normals", "displaced_points", "sample", "frame", "bump_sample",
                     "first_order_error_bound", "angle_between", "accuracy"]:
            self.assertTrue(getattr(wrinkle, name).__doc__)


class Textures(unittest.TestCase):
    def test_image_round_trip_and_orientation(self):
        import tempfile
        rng = np.random.default_rng(2)
        img = (rng.integers(0, 65536, (5, 7, 3)) / 65535.0).astype(np.float32)
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "x.png")
            wrinkle.write_image(p, img, bits=16)
            self.assertTrue(np.array_equal(wrinkle.read_image(p), img))
            top = wrinkle.read_image(os.path.join(DATA, "top_left_white.png"))
            self.assertEqual(top.shape, (2, 2, 1))
            self.assertEqual(top[0, 0, 0], 1.0)  # row 0 is the top row in Python
            with self.assertRaises(ValueError) as e:
                wrinkle.read_image(os.path.join(d, "missing.png"))
            self.assertIn("missing.png", str(e.exception))

    def test_bake_matches_the_cli(self):
        import tempfile
        torus = {"type": "torus", "major_radius": 1, "minor_radius": 0.4}
        m = wrinkle.bake(torus, WAVES, size=16)
        self.assertEqual(m.shape, (16, 16, 3))
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "n.png")
            subprocess.run([os.environ["WRINKLE_CLI"], "bake", "--surface", json.dumps(torus), "--bump", json.dumps(WAVES),
                            "--size", "16", "-o", p], check=True, capture_output=True)
            cli = wrinkle.read_image(p)
        self.assertTrue(np.array_equal(np.round(np.clip(m, 0, 1) * 255), np.round(cli * 255)))
        flat = wrinkle.bake(torus, {"type": "none"}, size=8)
        self.assertTrue(np.array_equal(np.round(flat * 255), np.broadcast_to([128, 128, 255], (8, 8, 3))))

    def test_export_and_engine_loss_match_the_cli(self):
        import tempfile
        sub = {"type": "subdivision", "mesh": os.path.join(DATA, "cube.obj")}
        with tempfile.TemporaryDirectory() as d:
            p, q = os.path.join(d, "py.glb"), os.path.join(d, "cli.glb")
            wrinkle.export(p, sub, WAVES, resolution=6, map_size=64)
            out = subprocess.run([os.environ["WRINKLE_CLI"], "export", "--surface", json.dumps(sub), "--bump",
                                  json.dumps(WAVES), "--resolution", "6", "--map-size", "64", "--report", "-o", q],
                                 check=True, capture_output=True, text=True).stdout
            with open(p, "rb") as a, open(q, "rb") as b:
                self.assertEqual(a.read(), b.read())
            with self.assertRaises(ValueError) as e:  # a bump needs a map or displace=True
                wrinkle.export(os.path.join(d, "x.glb"), sub, WAVES, resolution=6)
            self.assertIn("map_size", str(e.exception))
            self.assertFalse(os.path.exists(os.path.join(d, "x.glb")))
        r = wrinkle.engine_loss(sub, WAVES, resolution=6, map_size=64)
        self.assertEqual(r["reference"], "exact")
        q8 = r["quantization"][8]
        self.assertLessEqual(q8["max"], q8["bound"] + np.radians(0.05))
        self.assertEqual(q8["count"], r["texels"])
        # the CLI prints the same figures, in degrees
        line = next(l for l in out.splitlines() if l.strip().startswith("8-bit map"))
        self.assertAlmostEqual(float(line.split("max")[1].split("°")[0]), np.degrees(q8["max"]), places=4)
        for key in ("interpolation", "frame", "first_order"):
            self.assertGreater(r[key]["count"], 0, key)
        with self.assertRaises(ValueError) as e:
            wrinkle.engine_loss(sub, WAVES, map_size=8)
        self.assertIn("map_size", str(e.exception))

    def test_sample_texture(self):
        ramp = np.tile(np.arange(8, dtype=np.float32), (4, 1))  # value = column index
        s = np.array([0.5 / 8, 1.5 / 8, 2.0 / 8, 0.9])
        t = np.full(4, 0.5)
        out = wrinkle.sample_texture(ramp, s, t, wrap="clamp-to-edge")
        self.assertTrue(np.allclose(out[:, 0], [0, 1, 1.5, 6.7], atol=1e-12))
        self.assertTrue(np.array_equal(out[:, 3], np.ones(4)))
        with self.assertRaises(ValueError):
            wrinkle.sample_texture(ramp, s, t, filter="cubic")


class Render(unittest.TestCase):
    SCENE = {"camera": {"view": [{"translate": [0, 0, -3.6]}], "fovy": 40, "near": 0.5, "far": 10},
             "lights": [{"position": [3, 4, 2]}],
             "objects": [{"surface": {"type": "torus", "major_radius": 1, "minor_radius": 0.4},
                          "bump": {"type": "waves", "amplitude": 0.01, "fu": 20, "fv": 20},
                          "model": [{"rotate_x": -60}, {"rotate_z": 30}], "resolution": [60, 24],
                          "material": {"albedo": [0.8, 0.45, 0.25], "specular": 0.6, "shininess": 64}}],
             "settings": {"width": 96, "height": 54, "clear": [0.1, 0.1, 0.12, 1]}}

    def test_matches_the_cli(self):
        img = wrinkle.render(self.SCENE)
        self.assertEqual(img.shape, (54, 96, 4))
        self.assertEqual(img.dtype, np.uint8)
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "r.png")
            subprocess.run([os.environ["WRINKLE_CLI"], "render", json.dumps(self.SCENE), "-o", p], check=True,
                           stderr=subprocess.DEVNULL)
            cli = np.round(wrinkle.read_image(p) * 255).astype(np.uint8)
        self.assertTrue(np.array_equal(img, cli))
        # Row 0 is the top: the clear color in the corners, the torus in the middle band.
        self.assertEqual(list(img[0, 0]), [26, 26, 31, 255])
        self.assertGreater(int(np.count_nonzero(img[:, :, 0] != 26)), 500)
        # Overrides and thread counts.
        small = wrinkle.render(self.SCENE, width=32, height=18, threads=1)
        self.assertEqual(small.shape, (18, 32, 4))
        self.assertTrue(np.array_equal(small, wrinkle.render(self.SCENE, width=32, height=18, threads=2)))

    def test_float_target(self):
        scene = json.loads(json.dumps(self.SCENE))
        scene["settings"]["target"] = "float"
        f = wrinkle.render(scene)
        self.assertEqual(f.dtype, np.float32)
        self.assertEqual(f.shape, (54, 96, 4))
        # Quantized, the float render is the RGBA8 render.
        self.assertTrue(np.array_equal(np.round(np.clip(f, 0, 1) * 255).astype(np.uint8), wrinkle.render(self.SCENE)))

    def test_errors(self):
        bad = json.loads(json.dumps(self.SCENE))
        bad["objects"][0]["material"]["shininess"] = -3
        with self.assertRaisesRegex(ValueError, r"scene\.objects\[0\]\.material\.shininess"):
            wrinkle.render(bad)
        bad["objects"][0]["material"]["shininess"] = float("nan")
        with self.assertRaisesRegex(ValueError, "finite"):
            wrinkle.render(bad)


class ZeroCopy(unittest.TestCase):
    def test_peak_memory_is_the_output(self):
        n = 10 ** 7
        u, v = random_uv(n, 5)
        s, b = wrinkle.surface(TORUS), wrinkle.bump(WAVES)
        before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
        out = wrinkle.normals(s, b, u, v)
        grown = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024 - before
        # The output is n × 3 doubles (240 MB); copies of u and v would add 160 MB more.
        # 16 MiB of slack covers the allocator and the per-chunk buffers.
        self.assertLessEqual(grown, out.nbytes + (16 << 20), f"peak grew by {grown / 1e6:.0f} MB")
        self.assertEqual(out.shape, (n, 3))
        # A strided (non-contiguous) input is copied, and still correct.
        self.assertTrue(np.array_equal(wrinkle.normals(s, b, u[:2000:2], v[:2000:2]), out[:2000:2]))



def torus_waves_normals(u, v):  # a module-level function: multiprocessing pickles it by name
    return wrinkle.normals(TORUS, WAVES, u, v)


class Threads(unittest.TestCase):
    def test_same_bits_at_any_thread_count(self):
        u, v = random_uv(50000, 9)
        face = (np.arange(50000) % 6).astype(np.int32)
        cube = wrinkle.surface({"type": "subdivision", "mesh": os.path.join(DATA, "cube.obj")})
        img = np.random.default_rng(20).random((300, 200, 4), dtype=np.float32)
        calls = [
            lambda t: wrinkle.normals(TORUS, WAVES, u, v, threads=t),
            lambda t: wrinkle.displaced_points(TORUS, WAVES, u, v, threads=t),
            lambda t: wrinkle.first_order_error_bound(TORUS, WAVES, u, v, threads=t),
            lambda t: wrinkle.sample(TORUS, u, v, threads=t)["p_uv"],
            lambda t: wrinkle.sample(cube, u, v, face=face, threads=t)["p_uu"],
            lambda t: wrinkle.frame(cube, u, v, face=face, threads=t)["n_u"],
            lambda t: wrinkle.bump_sample(NOISE, u, v, threads=t)["d_u"],
            lambda t: wrinkle.angle_between(wrinkle.normals(TORUS, WAVES, u, v),
                                            wrinkle.normals(TORUS, WAVES, u, v, "first-order"), threads=t),
            lambda t: wrinkle.bake(TORUS, WAVES, size=200, threads=t),
            lambda t: wrinkle.sample_texture(img, u, v, filter="trilinear", lod=1.5, threads=t),
            lambda t: wrinkle.composite(img, img[::-1].copy(), "SRC_ALPHA,ONE_MINUS_SRC_ALPHA",
                                        eight_bit=True, threads=t),
            lambda t: wrinkle.average([img, img[::-1].copy(), img[:, ::-1].copy()], threads=t),
        ]
        for k, call in enumerate(calls):
            one = call(1)
            for t in (2, 3, 0):
                self.assertTrue(np.array_equal(one, call(t)), f"call {k}, threads={t}")
        with self.assertRaisesRegex(ValueError, "threads"):
            wrinkle.normals(TORUS, WAVES, u, v, threads=-1)
        with self.assertRaisesRegex(ValueError, "threads"):
            wrinkle.composite(img, img, "ONE,ZERO", threads=-2)
        with self.assertRaisesRegex(ValueError, "threads: must be from 0 .* to 4096, got 5000"):
            wrinkle.normals(TORUS, WAVES, u, v, threads=5000)
        # Refused on small inputs too, which run on one thread without asking how many.
        su, sv, small = u[:5], v[:5], np.zeros((4, 4, 4), np.float32)
        z = np.tile([0.0, 0.0, 1.0], (5, 1))
        for name, call in [
            ("angle_between", lambda t: wrinkle.angle_between(z, z, threads=t)),
            ("average", lambda t: wrinkle.average([small, small], threads=t)),
            ("bump_sample", lambda t: wrinkle.bump_sample(WAVES, su, sv, threads=t)),
            ("composite", lambda t: wrinkle.composite(small, small, "ONE,ZERO", threads=t)),
            ("displaced_points", lambda t: wrinkle.displaced_points(TORUS, WAVES, su, sv, threads=t)),
            ("first_order_error_bound",
             lambda t: wrinkle.first_order_error_bound(TORUS, WAVES, su, sv, threads=t)),
            ("frame", lambda t: wrinkle.frame(TORUS, su, sv, threads=t)),
            ("sample", lambda t: wrinkle.sample(TORUS, su, sv, threads=t)),
            ("sample_texture", lambda t: wrinkle.sample_texture(small, su, sv, threads=t)),
        ]:
            for bad in (-1, 5000):
                with self.assertRaisesRegex(ValueError, f"threads: .* got {bad}", msg=name):
                    call(bad)


class Fork(unittest.TestCase):
    def test_multiprocessing_fork_after_a_parallel_call(self):
        """A worker forked after a parallel call in the parent (multiprocessing's default start
        method on Linux) used to wait forever on OpenMP's pool; it now runs on one thread. Its
        arguments arrive unpickled, with a float64 dtype equal to numpy's but not the same object,
        which the module refused ("expected a float64 array, got dtype float64")."""
        import multiprocessing
        u, v = random_uv(200000, 8)
        parent = wrinkle.normals(TORUS, WAVES, u, v)  # OpenMP's pool now exists in this process
        with multiprocessing.get_context("fork").Pool(2) as pool:
            result = pool.apply_async(torus_waves_normals, (u, v))
            child = result.get(timeout=120)
        self.assertTrue(np.array_equal(parent, child))


class RefusesNonFinite(unittest.TestCase):
    """Issue 15.2: NaN and inf were accepted (normals (0, 0, 1), bound pi); numpy scalars in specs
    raised 'not JSON serializable'."""

    def test_nan_and_inf_name_the_first_bad_index(self):
        u, v = random_uv(10)
        for bad, name in [(np.nan, "nan"), (np.inf, "inf"), (-np.inf, "-inf")]:
            for fn in (lambda a, b: wrinkle.normals(TORUS, WAVES, a, b),
                       lambda a, b: wrinkle.displaced_points(TORUS, WAVES, a, b),
                       lambda a, b: wrinkle.first_order_error_bound(TORUS, WAVES, a, b),
                       lambda a, b: wrinkle.sample(TORUS, a, b),
                       lambda a, b: wrinkle.frame(TORUS, a, b),
                       lambda a, b: wrinkle.bump_sample(WAVES, a, b)):
                uu = u.copy()
                uu[3], uu[7] = bad, bad
                with self.assertRaises(ValueError) as e:
                    fn(uu, v)
                self.assertEqual(str(e.exception), f"u[3]: must be a finite number, got {name}")
                vv = v.copy()
                vv[5] = bad
                with self.assertRaises(ValueError) as e:
                    fn(u, vv)
                self.assertEqual(str(e.exception), f"v[5]: must be a finite number, got {name}")
        a = np.ones((4, 3))
        b = a.copy()
        b[2, 1] = np.nan
        with self.assertRaises(ValueError) as e:
            wrinkle.angle_between(a, b)
        self.assertIn("b (flattened)[7]: must be a finite number", str(e.exception))
        with self.assertRaises(ValueError) as e:
            wrinkle.sample_texture(np.ones((2, 2, 3), np.float32), [0.5, np.nan], [0.5, 0.5])
        self.assertEqual(str(e.exception), "s[1]: must be a finite number, got nan")
        # Lists go through the same check.
        with self.assertRaises(ValueError):
            wrinkle.normals(TORUS, WAVES, [0.1, float("nan")], [0.2, 0.3])

    def test_numpy_scalars_in_specs(self):
        torus = {"type": "torus", "major_radius": np.int64(1), "minor_radius": np.float64(0.4)}
        waves = {"type": "waves", "amplitude": np.float32(0.02), "fu": np.int32(3), "fv": np.uint8(2)}
        u, v = random_uv(50)
        self.assertTrue(np.array_equal(wrinkle.normals(torus, waves, u, v),
                                       wrinkle.normals(TORUS, {"type": "waves", "amplitude": float(np.float32(0.02)),
                                                               "fu": 3, "fv": 2}, u, v)))
        noise = {"type": "noise", "amplitude": 0.1, "frequency": 2, "octaves": np.int64(3), "seed": np.uint32(7)}
        self.assertEqual(wrinkle.bump(noise).type, "noise")
        bezier = {"type": "bezier", "control_points": np.array([[i % 4, i // 4, 0.1 * i] for i in range(16)], float)}
        self.assertEqual(wrinkle.surface(bezier).type, "bezier")
        with self.assertRaises(ValueError) as e:
            wrinkle.surface({"type": "sphere", "radius": np.float64("nan")})
        self.assertEqual(str(e.exception), "surface.radius: must be a finite number, got nan")
        with self.assertRaises(ValueError) as e:
            wrinkle.surface({"type": "sphere", "radius": object()})
        self.assertIn("surface.radius: expected a number, string, bool, list or dict", str(e.exception))


class Compositing(unittest.TestCase):
    """wrinkle.composite and wrinkle.average: the image-wide blending of raster/blend, as the CLI's
    `composite` and `average` do it."""

    def images(self):
        rng = np.random.default_rng(5)
        a = rng.integers(0, 256, (3, 5, 4)).astype(np.float32) / 255
        b = rng.integers(0, 256, (3, 5, 4)).astype(np.float32) / 255
        return a, b

    def test_float_formula(self):
        a, b = self.images()
        self.assertTrue(np.array_equal(wrinkle.composite(a, b, "ONE,ZERO"), a))
        self.assertTrue(np.array_equal(wrinkle.composite(a, b, "ZERO,ONE"), b))
        out = wrinkle.composite(a, b, "SRC_ALPHA,ONE_MINUS_SRC_ALPHA")
        alpha = a[:, :, 3:].astype(np.float64)
        want = a * alpha + b * (1 - alpha)  # the formula, in double, then stored as float32
        self.assertLess(np.abs(out - want).max(), 1e-6)
        self.assertGreater(np.abs(out - a).max(), 0.01)  # it is not a copy of either input
        mean = wrinkle.average([a, b, a])
        self.assertLess(np.abs(mean - (2 * a.astype(np.float64) + b) / 3).max(), 1e-6)

    def test_eight_bit_arithmetic(self):
        a, b = self.images()
        out = wrinkle.composite(a, b, "SRC_ALPHA,ONE_MINUS_SRC_ALPHA", eight_bit=True)
        s, d = np.rint(a * 255).astype(np.int64), np.rint(b * 255).astype(np.int64)

        def mul(x, y):  # GL's 8-bit product: round(x y / 255) as (t + (t >> 8) + 0x80) >> 8
            t = x * y
            return (t + (t >> 8) + 0x80) >> 8

        A = s[:, :, 3:]
        want = np.minimum(mul(s, A) + mul(d, 255 - A), 255)
        self.assertTrue(np.array_equal(np.rint(out * 255).astype(np.int64), want))
        self.assertTrue(np.array_equal(out * 255, np.rint(out * 255)))  # every value k/255

    def test_errors_name_the_argument(self):
        a, b = self.images()
        with self.assertRaises(ValueError) as e:
            wrinkle.composite(a, b, "HALF,ONE")
        self.assertIn("func: unknown blend factor", str(e.exception))
        with self.assertRaises(ValueError) as e:
            wrinkle.composite(a, b, "ONE,ONE", equation="PLUS")
        self.assertIn("equation:", str(e.exception))
        with self.assertRaises(ValueError) as e:
            wrinkle.composite(a, b, "ONE,ONE", constant=[0, 0, 0])
        self.assertIn("constant", str(e.exception))
        with self.assertRaises(ValueError) as e:
            wrinkle.composite(a, b[:2], "ONE,ONE")
        self.assertIn("src is 5 x 3 but dst is 5 x 2", str(e.exception))
        with self.assertRaises(ValueError) as e:
            wrinkle.average([a])
        self.assertIn("at least two", str(e.exception))


if __name__ == "__main__":
    unittest.main()
