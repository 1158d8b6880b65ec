"""The celkit Python module against independent references (scipy.ndimage, the celkit command line's
PNG read by a small decoder here) and its refusals of bad input. Run by ctest (python_module) with
PYTHONPATH at the built module and CELKIT_CLI at the command line."""
import json
import os
import struct
import subprocess
import sys
import tempfile
import unittest
import zlib

import numpy as np
from scipy import ndimage

import celkit

ASSETS = os.environ.get("CELKIT_ASSETS", os.path.join(os.path.dirname(__file__), "..", "..", "assets"))
SCENE = os.path.join(ASSETS, "samples", "character", "scene.json")


def read_png8(path):
    """8-bit, non-interlaced PNG (grey, RGB, RGBA) to an H x W x C uint8 array: an independent reader."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    w, h, depth, colour, _, _, interlace = header
    assert depth == 8 and interlace == 0
    c = {0: 1, 2: 3, 4: 2, 6: 4}[colour]
    raw = zlib.decompress(idat)
    out = np.zeros((h, w * c), np.int32)
    stride = w * c
    prev = np.zeros(stride, np.int32)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = np.frombuffer(raw, np.uint8, stride, y * (stride + 1) + 1).astype(np.int32)
        cur = np.zeros(stride, np.int32)
        for x in range(stride):
            a = cur[x - c] if x >= c else 0
            b = prev[x]
            cc = prev[x - c] if x >= c else 0
            if f == 0:
                p = 0
            elif f == 1:
                p = a
            elif f == 2:
                p = b
            elif f == 3:
                p = (a + b) // 2
            else:
                pa, pb, pc = abs(b - cc), abs(a - cc), abs(a + b - 2 * cc)
                p = a if pa <= pb and pa <= pc else (b if pb <= pc else cc)
            cur[x] = (line[x] + p) & 255
        out[y] = cur
        prev = cur
    return out.reshape(h, w, c).astype(np.uint8)


def ring_drawing(h=61, w=83):
    """A dark ring and a bar on white paper (a line drawing), float32."""
    y, x = np.mgrid[0:h, 0:w].astype(np.float32)
    r = np.hypot(x - 40.3, y - 29.7)
    img = np.ones((h, w), np.float32)
    img[np.abs(r - 17) < 2.0] = 0.0
    img[45:48, 10:70] = 0.1
    return img


class Operators(unittest.TestCase):
    def test_devices_lists_dicts_with_one_chosen(self):
        devices = celkit.devices()
        self.assertIsInstance(devices, list)
        for d in devices:
            self.assertEqual(set(d), {"index", "name", "type", "compute", "chosen"})
        if devices:
            self.assertEqual(sum(d["chosen"] for d in devices), 1)

    def test_gaussian_keeps_mass_and_backends_agree(self):
        img = np.zeros((29, 37), np.float32)
        img[14, 18] = 1.0
        cpu = celkit.gaussian(img, 2.0, backend="cpu")
        self.assertEqual(cpu.shape, img.shape)
        self.assertEqual(cpu.dtype, np.float32)
        self.assertAlmostEqual(float(cpu.sum()), 1.0, places=5)
        ref = ndimage.gaussian_filter(img.astype(np.float64), 2.0, mode="nearest", truncate=3.0)
        self.assertLess(np.abs(cpu - ref).max(), 1e-6)  # the same sampled, normalised kernel
        gpu = celkit.gaussian(img, 2.0, backend="gpu")
        self.assertLess(np.abs(gpu - cpu).max(), 1e-6)

    def test_log_matches_scipy_gaussian_laplace(self):
        img = ring_drawing()
        for sigma in (1.5, 2.0, 3.0):
            ours = celkit.log_filter(img, sigma, backend="cpu")
            # celkit: -sigma^2 lap(G * I), clamp-to-edge; scipy's is lap(G * I) with its own sampling.
            ref = -sigma ** 2 * ndimage.gaussian_laplace(img.astype(np.float64), sigma, mode="nearest")
            err = np.abs(ours - ref).max() / np.abs(ref).max()
            self.assertLess(err, 0.01, "sigma %g: max error %.4f of the peak" % (sigma, err))  # 0.3-0.6% seen
        gpu = celkit.log_filter(img, 2.0, backend="gpu")
        self.assertLess(np.abs(gpu - celkit.log_filter(img, 2.0, backend="cpu")).max(), 1e-4)
        dense = celkit.log_filter(img, 1.0, supersample=4, backend="cpu")
        self.assertEqual(dense.shape, (4 * img.shape[0], 4 * img.shape[1]))

    def test_distance_matches_scipy_edt(self):
        rng = np.random.default_rng(7)
        mask = rng.random((53, 71)) < 0.01
        mask[0, 0] = True
        ref = ndimage.distance_transform_edt(~mask)
        for backend in ("cpu", "gpu"):
            d = celkit.distance(mask, backend=backend)
            self.assertEqual(d.dtype, np.float32)
            self.assertLess(np.abs(d - ref).max(), 1e-4, backend)
        as_uint8 = celkit.distance(mask.astype(np.uint8) * 7, backend="cpu")
        self.assertLess(np.abs(as_uint8 - ref).max(), 1e-4)
        signed = celkit.distance(mask, signed=True, backend="cpu")
        self.assertEqual(signed.shape, mask.shape)

    def test_diffuse_fills_between_known_pixels(self):
        rgba = np.zeros((9, 31, 4), np.float32)
        rgba[:, 0] = (0.0, 0.2, 1.0, 1.0)
        rgba[:, -1] = (1.0, 0.2, 0.0, 1.0)
        out = celkit.diffuse(rgba, backend="cpu")
        self.assertEqual(out.shape, (9, 31, 3))
        # The harmonic fill between two constant columns is linear in x.
        expected = np.linspace(0.0, 1.0, 31, dtype=np.float32)
        self.assertLess(np.abs(out[:, :, 0] - expected).max(), 1e-4)
        self.assertLess(np.abs(out[:, :, 1] - 0.2).max(), 1e-4)

    def test_segment_labels_regions(self):
        img = ring_drawing()
        s = celkit.segment(img, backend="cpu")
        self.assertEqual(s["labels"].shape, img.shape)
        self.assertEqual(s["classes"].shape, img.shape)
        self.assertGreaterEqual(len(s["regions"]), 2)  # inside and outside the ring at least
        self.assertEqual(s["labels"].max(), len(s["regions"]))
        self.assertGreater(s["sigma"], 0.0)


class Render(unittest.TestCase):
    def test_render_equals_the_command_lines_png(self):
        passes = celkit.render(SCENE, backend="cpu")
        color = passes["color"]
        self.assertEqual(color.shape[2], 4)
        for name in ("labels", "depth", "normals", "uv", "shading", "ao"):
            self.assertEqual(passes[name].shape[:2], color.shape[:2], name)
        with tempfile.TemporaryDirectory() as d:
            png = os.path.join(d, "frame.png")
            subprocess.run([os.environ["CELKIT_CLI"], "render", SCENE, "-o", png, "--backend", "cpu"], check=True,
                           stdout=subprocess.DEVNULL)
            cli = read_png8(png).astype(np.float32) / 255.0
        self.assertEqual(cli.shape, color.shape)
        self.assertLessEqual(np.abs(cli - np.clip(color, 0, 1)).max(), 0.5 / 255 + 1e-6)
        # color_linear is the same frame in scene-linear light: color is its sRGB encoding (IEC 61966-2-1).
        lin = passes["color_linear"]
        encoded = np.where(lin <= 0.0031308, 12.92 * lin, 1.055 * np.power(np.maximum(lin, 0), 1 / 2.4) - 0.055)
        self.assertLessEqual(np.abs(encoded[..., :3] - color[..., :3]).max(), 1e-5)
        self.assertTrue(np.array_equal(lin[..., 3], color[..., 3]))

    def test_later_frames_go_through_the_chain(self):
        p2 = celkit.render(SCENE, frame=2, backend="cpu")
        p1 = celkit.render(SCENE, frame=1, backend="cpu")
        self.assertEqual(p2["color"].shape, p1["color"].shape)
        self.assertGreater(np.abs(p2["color"] - p1["color"]).max(), 0.1)  # the character moved


class BadInput(unittest.TestCase):
    def test_missing_and_bad_scenes(self):
        with self.assertRaises(FileNotFoundError):
            celkit.render("/nonexistent/scene.json")
        with tempfile.TemporaryDirectory() as d:
            with open(SCENE) as f:
                scene = json.load(f)
            scene["shading"] = {"light": "up"}
            bad = os.path.join(d, "bad.json")
            with open(bad, "w") as f:
                json.dump(scene, f)
            with self.assertRaises(ValueError) as e:
                celkit.render(bad, backend="cpu")
            self.assertIn("shading.light", str(e.exception))
        with self.assertRaises(ValueError):
            celkit.render(SCENE, frame=0)

    def test_arrays_of_the_wrong_kind_or_shape(self):
        with self.assertRaises(TypeError):
            celkit.gaussian(np.zeros((4, 4), complex), 1.0)
        with self.assertRaises(TypeError):
            celkit.gaussian(np.array([["a"]]), 1.0)
        with self.assertRaises(TypeError):
            celkit.gaussian("image", 1.0)
        with self.assertRaises(ValueError):
            celkit.gaussian(np.zeros((2, 3, 4, 5), np.float32), 1.0)
        with self.assertRaises(ValueError):
            celkit.gaussian(np.zeros((3, 3, 5), np.float32), 1.0)
        with self.assertRaises(ValueError):
            celkit.gaussian(np.zeros((0, 3), np.float32), 1.0)
        with self.assertRaises(TypeError):
            celkit.distance(np.zeros((4, 4), np.float32))
        with self.assertRaises(ValueError):
            celkit.log_filter(np.zeros((4, 4), np.float32), 1.0, supersample=3)
        with self.assertRaises(ValueError):
            celkit.gaussian(np.zeros((4, 4), np.float32), 1.0, backend="tpu")
        with self.assertRaises(ValueError):
            celkit.diffuse(np.zeros((4, 4, 3), np.float32))  # no alpha
        # Other dtypes are converted: float64 and ints give the float32 result.
        img = np.arange(30, dtype=np.float64).reshape(5, 6)
        np.testing.assert_allclose(celkit.gaussian(img, 1.0, backend="cpu"),
                                   celkit.gaussian(img.astype(np.float32), 1.0, backend="cpu"), rtol=0, atol=1e-6)

    def test_gpu_without_a_device_is_a_runtime_error(self):
        code = ("import celkit, numpy\n"
                "try:\n celkit.gaussian(numpy.zeros((4, 4), numpy.float32), 1.0, backend='gpu')\n"
                "except RuntimeError as e:\n print('RuntimeError', e)\n")
        env = dict(os.environ, VK_ICD_FILENAMES="/nonexistent.json", VK_DRIVER_FILES="/nonexistent.json")
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
        self.assertEqual(out.returncode, 0, out.stderr)
        self.assertIn("RuntimeError", out.stdout)
        # auto falls back to the CPU path
        code = "import celkit, numpy\nprint(celkit.gaussian(numpy.ones((4, 4), numpy.float32), 1.0).sum())\n"
        out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
        self.assertEqual(out.returncode, 0, out.stderr)
        self.assertAlmostEqual(float(out.stdout), 16.0, places=4)


if __name__ == "__main__":
    unittest.main(verbosity=2)
