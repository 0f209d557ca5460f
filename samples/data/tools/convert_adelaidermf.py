#!/usr/bin/env python3
# This file is part of OpenCV project.
# It is subject to the license terms in the LICENSE file found in the top-level directory
# of this distribution and at http://opencv.org/license.html.
"""Convert the AdelaideRMF homography data (MATLAB .mat) into files OpenCV reads.

For every <scene>.mat of the source folder this writes, into <out>/adelaidermf/:
  <scene>.yml     cv::FileStorage YAML: src, dst (Nx2 CV_64F pixel coordinates, x = column,
                  y = row, origin top-left, as in the .mat), labels (Nx1 CV_32S, 0 = outlier,
                  1..K = plane), numPlanes (K), image1, image2 (names relative to the YAML);
  <scene>_1.jpg,  the two views as JPEG. The .mat images are RGB; JPEG stores colour (YCbCr
  <scene>_2.jpg   derived from RGB), so cv::imread returns them in OpenCV's BGR order.

The images are never resized (the coordinates must stay valid); if all JPEGs together exceed
--max-mb at --quality, the quality is lowered in steps of 5 until they fit.

Usage:
  python3 convert_adelaidermf.py /path/to/adelaidermf-h [--out samples/data]
Needs numpy, scipy (scipy.io.loadmat) and Pillow (JPEG encoder): pip install numpy scipy pillow
"""

import argparse
import glob
import io
import os
import sys

import numpy as np

# ---------------------------------------------------------------------------------------------
# Minimal cv::FileStorage YAML writer (also used by convert_merton.py).


def _fmt(v, dt):
    return repr(float(v)) if dt == 'd' else str(int(v))


class FileStorageWriter:
    """Writes %YAML:1.0 as cv::FileStorage does: ints, reals, strings and 2-D numpy arrays
    as !!opencv-matrix (float64 -> dt 'd' = CV_64F, int32 -> dt 'i' = CV_32S). Reals are
    written with repr(), so they read back bit-exactly."""

    _DT = {np.dtype(np.float64): 'd', np.dtype(np.int32): 'i'}

    def __init__(self, path):
        self._f = open(path, 'w', encoding='ascii', newline='\n')
        self._f.write('%YAML:1.0\n---\n')

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self._f.close()

    def comment(self, text):
        for line in text.splitlines():
            self._f.write(('# ' + line).rstrip() + '\n')

    def write(self, key, value):
        if isinstance(value, np.ndarray):
            self._write_mat(key, value)
        elif isinstance(value, str):
            self._f.write('%s: "%s"\n' % (key, value.replace('"', '\\"')))
        elif isinstance(value, (bool, np.bool_)):
            raise TypeError('%s: bool is not a FileStorage type, write 0/1' % key)
        elif isinstance(value, (int, np.integer)):
            self._f.write('%s: %d\n' % (key, int(value)))
        elif isinstance(value, (float, np.floating)):
            self._f.write('%s: %s\n' % (key, repr(float(value))))
        else:
            raise TypeError('%s: unsupported type %r' % (key, type(value)))

    def _write_mat(self, key, m):
        if m.ndim == 1:
            m = m.reshape(-1, 1)
        if m.ndim != 2 or m.dtype not in self._DT:
            raise TypeError('%s: need a 2-D float64 or int32 array, got %s %s'
                            % (key, m.shape, m.dtype))
        dt = self._DT[m.dtype]
        self._f.write('%s: !!opencv-matrix\n   rows: %d\n   cols: %d\n   dt: %s\n'
                      % (key, m.shape[0], m.shape[1], dt))
        items = [_fmt(v, dt) for v in m.ravel()]
        lines, cur = [], ''
        for i, s in enumerate(items):
            piece = s + (', ' if i + 1 < len(items) else '')
            if cur and len(cur) + len(piece) > 90:
                lines.append(cur.rstrip())
                cur = ''
            cur += piece
        lines.append(cur.rstrip())
        self._f.write('   data: [ ' + '\n       '.join(lines) + ' ]\n')


# ---------------------------------------------------------------------------------------------


def encode_jpeg(rgb, quality):
    from PIL import Image  # imported here so that convert_merton.py does not need Pillow
    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(rgb), 'RGB').save(buf, 'JPEG', quality=quality)
    return buf.getvalue()


def load_scene(path):
    from scipy.io import loadmat
    m = loadmat(path)
    data = np.asarray(m['data'], np.float64)
    labels = np.asarray(m['label']).ravel().astype(np.int32)
    img1, img2 = m['img1'], m['img2']
    if data.shape[0] != 6 or data.shape[1] != labels.size:
        raise ValueError('%s: data is %s, labels %d' % (path, data.shape, labels.size))
    if not (np.allclose(data[2], 1) and np.allclose(data[5], 1)):
        raise ValueError('%s: rows 3 and 6 of data are not 1' % path)
    if img1.ndim != 3 or img1.shape[2] != 3 or img1.dtype != np.uint8 or img2.shape != img1.shape:
        raise ValueError('%s: images are not HxWx3 uint8 of equal size' % path)
    src = np.ascontiguousarray(data[0:2].T)
    dst = np.ascontiguousarray(data[3:5].T)
    h, w = img1.shape[:2]
    for name, pts in (('image 1', src), ('image 2', dst)):
        if pts.min() < -1 or (pts[:, 0] > w).any() or (pts[:, 1] > h).any():
            raise ValueError('%s: points outside %s (%dx%d)' % (path, name, w, h))
    return src, dst, labels, img1, img2


def encode_all(scenes, quality, max_bytes):
    while True:
        jpegs = {name: (encode_jpeg(s[3], quality), encode_jpeg(s[4], quality))
                 for name, s in scenes.items()}
        total = sum(len(a) + len(b) for a, b in jpegs.values())
        if total <= max_bytes or quality <= 50:
            return jpegs, quality, total
        print('JPEG total %.2f MB at quality %d > %.2f MB, lowering quality'
              % (total / 2**20, quality, max_bytes / 2**20))
        quality -= 5


def write_scene(out_dir, name, scene, jpegs, quality):
    src, dst, labels, img1, _ = scene
    num_planes = int(labels.max())
    counts = np.bincount(labels, minlength=num_planes + 1)
    with FileStorageWriter(os.path.join(out_dir, name + '.yml')) as fs:
        fs.comment('AdelaideRMF (homography subset), scene "%s". Cite: H. S. Wong, T.-J. Chin,\n'
                   'J. Yu, D. Suter, "Dynamic and Hierarchical Multi-Structure Geometric Model\n'
                   'Fitting", ICCV 2011. Converted by samples/data/tools/convert_adelaidermf.py.\n'
                   'src/dst: pixel coordinates (x = column, y = row, origin top-left) in image1 /\n'
                   'image2; labels: 0 = gross outlier, 1..numPlanes = plane (hand-made labels:\n'
                   'a few are off by tens of pixels). Images: %dx%d, JPEG quality %d.'
                   % (name, img1.shape[1], img1.shape[0], quality))
        fs.write('numPlanes', num_planes)
        fs.write('image1', name + '_1.jpg')
        fs.write('image2', name + '_2.jpg')
        fs.write('src', src)
        fs.write('dst', dst)
        fs.write('labels', labels.reshape(-1, 1))
    for k, data in enumerate(jpegs, 1):
        with open(os.path.join(out_dir, '%s_%d.jpg' % (name, k)), 'wb') as f:
            f.write(data)
    return counts


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('source', help='folder with the AdelaideRMF <scene>.mat files')
    ap.add_argument('--out', default=os.path.dirname(here),
                    help='samples/data folder (default: the parent of this script\'s folder)')
    ap.add_argument('--quality', type=int, default=90, help='initial JPEG quality (90)')
    ap.add_argument('--max-mb', type=float, default=8.0,
                    help='budget for all JPEGs together, in MiB (8)')
    args = ap.parse_args()

    mats = sorted(glob.glob(os.path.join(args.source, '*.mat')))
    if not mats:
        sys.exit('no .mat files in %s' % args.source)
    scenes = {os.path.splitext(os.path.basename(p))[0]: load_scene(p) for p in mats}
    jpegs, quality, total = encode_all(scenes, args.quality, args.max_mb * 2**20)

    out_dir = os.path.join(args.out, 'adelaidermf')
    os.makedirs(out_dir, exist_ok=True)
    print('%-16s %5s  %s' % ('scene', 'N', 'outliers / points per plane'))
    for name, scene in scenes.items():
        counts = write_scene(out_dir, name, scene, jpegs[name], quality)
        print('%-16s %5d  %d / %s' % (name, counts.sum(), counts[0],
                                      ', '.join(str(c) for c in counts[1:])))
    print('%d scenes written to %s; JPEG quality %d, %.2f MB of images'
          % (len(scenes), out_dir, quality, total / 2**20))


if __name__ == '__main__':
    main()
