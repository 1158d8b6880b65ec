#!/usr/bin/env python3
# Evaluation of `celkit segment` against SVG ground truth (dev only, never run by CI or tests).
#
# Usage:
#   python3 tools/eval_segment.py [--celkit build/dev/tools/celkit] [--data ../shared/data/clipart]
#                                 [--keep DIR] [--clicks [--parts]] [NAME ...] [-- extra celkit segment options]
#   e.g. python3 tools/eval_segment.py --celkit build/helperA/tools/celkit -- --sigma 2
# Needs rsvg-convert, numpy and scipy (Debian: librsvg2-bin, python3-numpy, python3-scipy; run with the
# system python3 if another python3 on PATH lacks them). NAMEs default to the six cartoons of the data
# folder. --clicks also runs `celkit extract` once per part (see below; about a second per part).
#
# Ground truth: every painted SVG element is re-filled with a unique id colour (opacity 1, gradients
# dropped, strokes in a reserved outline colour) and rendered with shape-rendering crispEdges at the
# PNG's size; gradients fading to transparency (highlight overlays) draw nothing. Adjacent elements of
# one original fill colour are one region (they look like one). The outline is every stroke pixel plus
# the thin ink: pixels of near-black solid fills (each channel <= 64/255) that a morphological opening
# with a disk of radius --ink-radius removes (clipart draws outlines as black filled shapes; black
# areas wider than the disk, such as hair, stay regions), grown by one pixel for the anti-aliased
# fringe. GT regions are the 4-connected components of equal region id among the non-outline pixels;
# each is matched to the segment of highest IoU over non-outline pixels (segment 0, celkit's outline,
# never matches), as tests/segment_test_util.hpp scores the synthetic cartoons.
#
# Reported per image: GT regions of at least --min-area pixels matched at IoU 0.9 and 0.75; merges
# (segments that are the best match of two or more GT regions) and splits (GT regions whose pixels
# fall >= 20% each into two or more segments); and with --clicks, per GT part of at least --click-area
# pixels that is not the page: a one-point selection at its most interior pixel, `celkit extract`ed.
# A click succeeds when the command succeeds, the fragment holds at least half of the part and no more
# page pixels than 1% of the part beyond a 2 px fringe of the GT regions it holds. Ink kept: of the
# part's bordering ink (GT ink pixels, before the one-pixel growth, within 17 px whose straight path to
# the nearest pixel of the part runs through ink only and is no longer than the widest ink along it:
# the whole line across, at any width, without the lines that branch off at a junction), the share
# inside the fragment (alpha >= 0.5); the table gives, over the parts with at least --min-ink pixels of
# bordering ink ("inked"; a drawing without outlines has none), the median and how many keep >= 95%.
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zlib

import numpy as np
from scipy import ndimage

COLOURED = ["beethoveo_ganson", "card_figure_king_nicu_r", "crawfish1_bw_ganson", "new_penguin_charles_mcco_01",
            "rana01_architetto_france_01", "sailor_monkey_nicu_bucul_01"]
SHAPES = {"path", "rect", "circle", "ellipse", "polygon", "polyline", "line"}
SKIP = {"defs", "clipPath", "mask", "symbol", "pattern", "linearGradient", "radialGradient", "metadata", "marker"}
OUTLINE_ID = 0xFFFFFF


# --- PNG reading (8/16-bit grey, grey+alpha, RGB, RGBA; no interlace) --------------------------------
def read_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError(path + ": not a PNG")
    pos, idat, hdr = 8, [], None
    while pos < len(data):
        n = int.from_bytes(data[pos:pos + 4], "big")
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            hdr = body
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    w, h = int.from_bytes(hdr[0:4], "big"), int.from_bytes(hdr[4:8], "big")
    depth, ctype, interlace = hdr[8], hdr[9], hdr[12]
    if interlace or ctype == 3:
        raise ValueError(path + ": interlaced or palette PNG not supported")
    ch = {0: 1, 2: 3, 4: 2, 6: 4}[ctype]
    bpp = ch * depth // 8
    stride = w * bpp
    raw = zlib.decompress(b"".join(idat))
    out = bytearray(h * stride)
    prev = bytearray(stride)
    for y in range(h):
        f, cur = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if f == 1:
            for x in range(bpp, stride):
                cur[x] = (cur[x] + cur[x - bpp]) & 255
        elif f == 2:
            cur = bytearray(((np.frombuffer(cur, np.uint8).astype(np.uint16) + np.frombuffer(prev, np.uint8)) & 255)
                            .astype(np.uint8).tobytes())
        elif f == 3:
            for x in range(stride):
                a = cur[x - bpp] if x >= bpp else 0
                cur[x] = (cur[x] + ((a + prev[x]) >> 1)) & 255
        elif f == 4:
            for x in range(stride):
                a = cur[x - bpp] if x >= bpp else 0
                b, c = prev[x], prev[x - bpp] if x >= bpp else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                cur[x] = (cur[x] + (a if pa <= pb and pa <= pc else (b if pb <= pc else c))) & 255
        elif f != 0:
            raise ValueError(path + ": bad filter")
        out[y * stride:(y + 1) * stride] = cur
        prev = cur
    out = np.frombuffer(bytes(out), np.uint8).reshape(h, stride)
    if depth == 16:
        px = out.reshape(h, w * ch, 2).astype(np.uint32)
        return ((px[..., 0] << 8) | px[..., 1]).reshape(h, w, ch)
    return out.reshape(h, w, ch).astype(np.uint32)


# --- ground truth --------------------------------------------------------------------------------------
def parse_style(s):
    out = {}
    for item in (s or "").split(";"):
        if ":" in item:
            k, v = item.split(":", 1)
            out[k.strip()] = v.strip()
    return out


def local(tag):
    return tag.rsplit("}", 1)[-1]


def id_svg(svg_path):
    """The SVG with each painted element re-coloured by id; returns (svg bytes, colour key per id)."""
    ET.register_namespace("", "http://www.w3.org/2000/svg")
    tree = ET.parse(svg_path)
    root = tree.getroot()
    root.set("shape-rendering", "crispEdges")
    keys = [None]
    # Gradients that fade to transparency are shading overlays (a highlight over shapes drawn before):
    # they draw no region of their own.
    grads = {el.get("id"): el for el in root.iter() if local(el.tag) in ("linearGradient", "radialGradient")}
    href = "{http://www.w3.org/1999/xlink}href"

    def translucent(url):
        el, seen = grads.get(url[5:-1] if url.startswith("url(#") else None), 0
        while el is not None and seen < 8:
            stops = [s for s in el if local(s.tag) == "stop"]
            if stops:
                return any(float(parse_style(st.get("style")).get("stop-opacity", st.get("stop-opacity", "1"))) < 1
                           for st in stops)
            el, seen = grads.get((el.get(href) or el.get("href") or "#")[1:]), seen + 1
        return False

    def walk(el, inherited):
        tag = local(el.tag)
        if tag in SKIP:
            return
        props = dict(inherited)
        for k in ("fill", "stroke", "stroke-width", "fill-opacity", "opacity", "display", "visibility"):
            if el.get(k) is not None:
                props[k] = el.get(k)
        props.update(parse_style(el.get("style")))
        if tag == "g" or tag == "svg":
            el.set("style", (el.get("style") or "") + ";opacity:1")
        if tag in SHAPES and props.get("display") != "none" and props.get("visibility") != "hidden":
            fill = props.get("fill", "#000000")  # SVG's initial fill is black
            stroke = props.get("stroke", "none")
            width = props.get("stroke-width", "1")
            has_stroke = stroke != "none" and float(re.sub(r"[a-z%]+$", "", width) or 1) > 0
            style = el.get("style") or ""
            for k in ("fill", "stroke", "fill-opacity", "stroke-opacity", "opacity"):
                if k in el.attrib:
                    del el.attrib[k]
            add = ";opacity:1;fill-opacity:1;stroke-opacity:1;shape-rendering:crispEdges"
            if fill.startswith("url(") and translucent(fill):
                fill = "none"
            if fill != "none":
                keys.append(fill.lower())
                k = len(keys) - 1
                add += ";fill:#%06x" % k
            else:
                add += ";fill:none"
            add += (";stroke:#%06x" % OUTLINE_ID) if has_stroke else ";stroke:none"
            el.set("style", style + add)
        for child in el:
            walk(child, {k: v for k, v in props.items() if k not in ("opacity", "display")})

    walk(root, {})
    return ET.tostring(root), keys


def is_ink(colour):
    """A solid fill near black (each channel <= 0.25): outline ink when thin."""
    m = re.fullmatch(r"#([0-9a-f]{3}|[0-9a-f]{6})", colour)
    if not m:
        return colour == "black"
    h = m.group(1)
    if len(h) == 3:
        h = "".join(c * 2 for c in h)
    return all(int(h[i:i + 2], 16) <= 64 for i in (0, 2, 4))


def disk_offsets(r):
    return [(dy, dx) for dy in range(-r, r + 1) for dx in range(-r, r + 1) if dy * dy + dx * dx <= r * r]


def erode(mask, r):
    out = mask.copy()
    p = np.pad(mask, r, constant_values=False)
    h, w = mask.shape
    for dy, dx in disk_offsets(r):
        out &= p[r + dy:r + dy + h, r + dx:r + dx + w]
    return out


def dilate(mask, r):
    out = mask.copy()
    p = np.pad(mask, r, constant_values=False)
    h, w = mask.shape
    for dy, dx in disk_offsets(r):
        out |= p[r + dy:r + dy + h, r + dx:r + dx + w]
    return out


def components(ids, valid):
    """4-connected components of equal `ids` among `valid` pixels (label 0 elsewhere)."""
    h, w = ids.shape
    labels = np.zeros((h, w), np.int32)
    flat_ids, flat_valid, flat = ids.ravel(), valid.ravel(), labels.ravel()
    count = 0
    for start in np.flatnonzero(flat_valid):
        if flat[start]:
            continue
        count += 1
        flat[start] = count
        stack, v = [start], flat_ids[start]
        while stack:
            p = stack.pop()
            y, x = divmod(p, w)
            for q, ok in ((p - 1, x > 0), (p + 1, x + 1 < w), (p - w, y > 0), (p + w, y + 1 < h)):
                if ok and not flat[q] and flat_valid[q] and flat_ids[q] == v:
                    flat[q] = count
                    stack.append(q)
    return labels, count


def ground_truth(svg_path, png, ink_radius, tmp):
    h, w = png.shape[:2]
    svg, keys = id_svg(svg_path)
    src = os.path.join(tmp, "ids.svg")
    out = os.path.join(tmp, "ids.png")
    open(src, "wb").write(svg)
    subprocess.run(["rsvg-convert", "-w", str(w), "-h", str(h), "-o", out, src], check=True)
    rgba = read_png(out)
    ids = (rgba[..., 0] << 16) | (rgba[..., 1] << 8) | rgba[..., 2]
    ids = ids.astype(np.int64)
    ids[rgba[..., 3] < 128] = 0  # the page
    stroke = ids == OUTLINE_ID
    # One region id per original fill colour; the page is its own.
    key_index = {}
    region_of_id = np.zeros(len(keys), np.int64)
    for i, k in enumerate(keys[1:], 1):
        region_of_id[i] = key_index.setdefault(k, len(key_index) + 1)
    regions = np.where(stroke | (ids >= len(keys)), 0, region_of_id[np.minimum(ids, len(keys) - 1)])
    ink_key = np.zeros(len(key_index) + 1, bool)
    for k, r in key_index.items():
        ink_key[r] = is_ink(k)
    ink = ink_key[regions] & (regions > 0)
    thin_ink = ink & ~dilate(erode(ink, ink_radius), ink_radius)
    ink_core = stroke | thin_ink
    outline = dilate(ink_core, 1)
    labels, count = components(regions, ~outline)
    # The page: nothing drawn, or GT regions on the image border in the border's commonest colour (an
    # SVG may paint its page as a white shape).
    page = (rgba[..., 3] < 128) & ~outline
    colour = png[..., :3].astype(np.int64)
    key = (colour[..., 0] << 16) | (colour[..., 1] << 8) | colour[..., 2]
    border = np.concatenate([key[0], key[-1], key[:, 0], key[:, -1]])
    paper = np.bincount(border).argmax()
    paper_rgb = np.array([paper >> 16, (paper >> 8) & 255, paper & 255])
    edge_ids = np.unique(np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]]))
    for t in edge_ids[edge_ids > 0]:
        m = labels == t
        if np.abs(np.median(colour[m], axis=0) - paper_rgb).max() <= 10:
            page |= m
    return labels, count, outline, page, ink_core


def score(gt, count, outline, seg, min_area):
    valid = ~outline
    g, s = gt[valid].astype(np.int64), seg[valid].astype(np.int64)
    gt_area = np.bincount(g, minlength=count + 1)
    seg_area = np.bincount(s)
    stride = int(s.max()) + 1
    uniq, inter = np.unique(g * stride + s, return_counts=True)
    best = np.zeros(count + 1)
    best_seg = np.zeros(count + 1, np.int64)
    parts = {}
    for key, n in zip(uniq, inter):
        t, sid = divmod(int(key), stride)
        if t == 0 or sid == 0:
            continue
        iou = n / (gt_area[t] + seg_area[sid] - n)
        if iou > best[t]:
            best[t], best_seg[t] = iou, sid
        if n >= 0.2 * gt_area[t]:
            parts[t] = parts.get(t, 0) + 1
    big = [t for t in range(1, count + 1) if gt_area[t] >= min_area]
    ious = [best[t] for t in big]
    matched_by = {}
    for t in big:
        if best_seg[t]:
            matched_by[best_seg[t]] = matched_by.get(best_seg[t], 0) + 1
    return {"n": len(big), "iou90": sum(1 for v in ious if v >= 0.9), "iou75": sum(1 for v in ious if v >= 0.75),
            "mean": float(np.mean(ious)) if ious else 0.0,
            "merges": sum(1 for v in matched_by.values() if v >= 2),
            "splits": sum(1 for t in big if parts.get(t, 0) >= 2)}


def bordering_ink(part, outline, reach=17):
    """Outline pixels across the line from `part`: within `reach`, with a straight path to the nearest
    pixel of the part that runs through ink only and is no longer than the widest ink along it (twice
    the largest distance to non-ink, plus a pixel): the whole line across at any width, not the lines
    that branch off it at a junction."""
    dist, (iy, ix) = ndimage.distance_transform_edt(~part, return_indices=True)
    depth = ndimage.distance_transform_edt(outline)
    ys, xs = np.nonzero(outline & (dist <= reach))
    ok = np.ones(len(ys), bool)
    widest = depth[ys, xs].copy()
    ty, tx = iy[ys, xs], ix[ys, xs]
    steps = int(reach) + 1
    for k in range(1, steps):
        f = k / steps
        sy = np.rint(ys + (ty - ys) * f).astype(int)
        sx = np.rint(xs + (tx - xs) * f).astype(int)
        ok &= outline[sy, sx] | part[sy, sx]
        widest = np.maximum(widest, depth[sy, sx])
    ok &= dist[ys, xs] <= 2 * widest + 1
    out = np.zeros_like(outline)
    out[ys[ok], xs[ok]] = True
    return out


def clicks(celkit, png_path, gt, count, ink_core, page, click_area, extra, tmp):
    """Per GT part: (success, ink kept share, fragment's page pixels)."""
    results = []
    for t in range(1, count + 1):
        part = gt == t
        area = int(part.sum())
        if area < click_area or (part & page).sum() > 0.5 * area:
            continue
        inner = ndimage.distance_transform_edt(part)
        y, x = np.unravel_index(int(np.argmax(inner)), inner.shape)
        sel, frag = os.path.join(tmp, "sel.json"), os.path.join(tmp, "frag.png")
        json.dump({"points": [[x + 0.5, y + 0.5]]}, open(sel, "w"))
        if os.path.exists(frag):
            os.remove(frag)
        run = subprocess.run([celkit, "extract", png_path, "--select", sel, "-o", frag] + extra,
                             capture_output=True, text=True)
        ink = bordering_ink(part, ink_core)
        ink_px = int(ink.sum())
        if run.returncode != 0:
            results.append((False, 0.0, 0, area, ink_px, (x, y), None))
            continue
        alpha = read_png(frag)[..., 3] >= 128
        held = (alpha & part).sum() / area
        # Page pixels beyond a 2 px fringe of what the fragment holds (the GT regions it holds half of
        # or more): where a line-less edge lies is ambiguous by a pixel or two.
        areas = np.bincount(gt.ravel(), minlength=count + 1)
        inside = np.bincount(gt[alpha], minlength=count + 1)
        held_ids = np.flatnonzero((inside * 2 >= areas) & (areas > 0))
        held_ids = held_ids[held_ids > 0]
        fringe = ndimage.distance_transform_edt(~np.isin(gt, held_ids)) <= 2
        page_px = int((alpha & page & ~fringe).sum())
        kept = (alpha & ink).sum() / max(ink_px, 1)
        results.append((held >= 0.5 and page_px <= 0.01 * area, float(kept), page_px, area, ink_px, (x, y), ink & ~alpha))
    return results


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description="score celkit segment against SVG ground truth")
    ap.add_argument("names", nargs="*", default=COLOURED)
    ap.add_argument("--celkit", default=os.path.join(here, "..", "build", "release", "tools", "celkit"))
    ap.add_argument("--data", default=os.path.join(here, "..", "..", "shared", "data", "clipart"))
    ap.add_argument("--min-area", type=int, default=100)
    ap.add_argument("--ink-radius", type=int, default=8)
    ap.add_argument("--min-ink", type=int, default=16, help="parts with less bordering ink (pixels) have none to keep")
    ap.add_argument("--clicks", action="store_true", help="also extract each part with one click")
    ap.add_argument("--click-area", type=int, default=400, help="smallest part clicked (pixels)")
    ap.add_argument("--keep", help="folder to keep the ground-truth and label maps in (.npy)")
    ap.add_argument("--parts", action="store_true",
                    help="with --clicks: a line per clicked part (its point, area, ink kept, page pixels); with "
                         "--keep also NAME.missed_ink.npy, the bordering ink the clicks' fragments left out")
    a = ap.parse_args(argv)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in a.names:
            png_path = os.path.join(a.data, name + ".png")
            png = read_png(png_path)
            gt, count, outline, page, ink_core = ground_truth(os.path.join(a.data, name + ".svg"), png, a.ink_radius, tmp)
            labels_path = os.path.join(tmp, name + ".labels.png")
            run = subprocess.run([a.celkit, "segment", png_path, "--labels", labels_path] + extra,
                                 check=True, capture_output=True, text=True)
            m = re.search(r"sigma ([0-9.]+), (\d+) regions", run.stdout)
            seg = read_png(labels_path)[..., 0].astype(np.int64)
            row = score(gt, count, outline, seg, a.min_area)
            row.update(name=name, sigma=m.group(1) if m else "?", segs=m.group(2) if m else "?")
            if a.clicks:
                c = clicks(a.celkit, png_path, gt, count, ink_core, page, a.click_area, extra, tmp)
                # Ink kept counts the parts that have bordering ink (at least --min-ink pixels): a part
                # of an outline-less drawing (the frog) has none to keep.
                inked = [r for r in c if r[4] >= a.min_ink]
                row.update(parts=len(c), ok=sum(1 for r in c if r[0]), inked=len(inked),
                           ink=float(np.median([r[1] for r in inked])) if inked else float("nan"),
                           ink95=sum(1 for r in inked if r[1] >= 0.95))
                if a.parts:  # one line per clicked part, and (with --keep) the ink it missed
                    for r in c:
                        print("  %s part at (%d, %d): area %d, %s, bordering ink %d px, kept %.3f, page %d px" %
                              (name, r[5][0], r[5][1], r[3], "ok" if r[0] else "FAILED", r[4], r[1], r[2]))
                    if a.keep:
                        missed = np.zeros(gt.shape, bool)
                        for r in c:
                            if r[6] is not None:
                                missed |= r[6]
                        os.makedirs(a.keep, exist_ok=True)
                        np.save(os.path.join(a.keep, name + ".missed_ink.npy"), missed)
            rows.append(row)
            if a.keep:
                os.makedirs(a.keep, exist_ok=True)
                np.save(os.path.join(a.keep, name + ".gt.npy"), gt)
                np.save(os.path.join(a.keep, name + ".outline.npy"), outline)
                np.save(os.path.join(a.keep, name + ".seg.npy"), seg)
    head = "%-28s %6s %7s %8s %6s %6s %6s %6s %5s" % ("image", "GT>=%d" % a.min_area, "IoU.9", "IoU.75", "mean",
                                                     "merges", "splits", "sigma", "segs")
    if a.clicks:
        head += " %6s %7s %6s %10s %8s" % ("parts", "clicks", "inked", "ink kept", ">=95%")
    print(head)
    for r in rows:
        line = "%-28s %6d %7d %8d %6.3f %6d %6d %6s %5s" % (r["name"], r["n"], r["iou90"], r["iou75"], r["mean"],
                                                            r["merges"], r["splits"], r["sigma"], r["segs"])
        if a.clicks:
            line += " %6d %7d %6d %10s %8d" % (r["parts"], r["ok"], r["inked"],
                                               "-" if r["inked"] == 0 else "%.3f" % r["ink"], r["ink95"])
        print(line)
    n = sum(r["n"] for r in rows)
    mean_all = sum(r["mean"] * r["n"] for r in rows) / max(n, 1)
    line = "%-28s %6d %7d %8d %6.3f %6d %6d" % ("total (mean weighted by GT)", n, sum(r["iou90"] for r in rows),
                                                 sum(r["iou75"] for r in rows), mean_all,
                                                 sum(r["merges"] for r in rows), sum(r["splits"] for r in rows))
    if a.clicks:
        line += " %19d %7d %6d %10s %8d" % (sum(r["parts"] for r in rows), sum(r["ok"] for r in rows),
                                            sum(r["inked"] for r in rows), "", sum(r["ink95"] for r in rows))
    print(line)


if __name__ == "__main__":
    main()
