# This file is part of OpenCV project.
# It is subject to the license terms in the LICENSE file found in the top-level directory
# of this distribution and at http://opencv.org/license.html.
"""Readers of the bundled data (samples/data, see its README.md) shared by the Python samples.

AdelaideRMF: H. S. Wong, T.-J. Chin, J. Yu, D. Suter, "Dynamic and Hierarchical Multi-Structure
Geometric Model Fitting", ICCV 2011.
"""
import os
import sys

import cv2 as cv


def load_adelaide(data, scene, image_key="image2"):
    """src, dst (N x 2), labels (N; 0 = false match, 1..K = plane) of an AdelaideRMF scene, and
    its image `image_key` ("image1" or "image2"), BGR."""
    path = os.path.join(data, "adelaidermf", scene + ".yml")
    fs = cv.FileStorage(path, cv.FILE_STORAGE_READ)
    if not fs.isOpened():
        sys.exit("error: cannot read %s" % path)
    src, dst = fs.getNode("src").mat(), fs.getNode("dst").mat()
    labels = fs.getNode("labels").mat().ravel()
    image = cv.imread(os.path.join(data, "adelaidermf", fs.getNode(image_key).string()))
    if image is None:
        sys.exit("error: cannot read %s of %s" % (image_key, path))
    return src, dst, labels, image
