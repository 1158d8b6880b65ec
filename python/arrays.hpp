// numpy arrays <-> celkit images for the Python module: H x W or H x W x C (C-contiguous, row-major,
// channels last) against celkit's planar images (one plane per channel).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include "celkit/core/image.hpp"

namespace celkit::python {

namespace py = pybind11;

// Any real numeric array (bool, integers, floats) of 2 dimensions, or 3 with 1-4 channels, as float32;
// TypeError for other kinds (complex, object, strings), ValueError for other shapes or an empty array.
ImageF image_from(const py::handle& object, const char* what);
// A boolean or integer mask: non-zero marks a feature (1 channel).
ImageU8 mask_from(const py::handle& object, const char* what);

// H x W for one channel, H x W x C otherwise (float32).
py::array_t<float> to_array(const ImageF& image);
py::array_t<std::int32_t> to_array(const ImageI32& image);
py::array_t<std::uint8_t> to_array(const ImageU8& image);

}  // namespace celkit::python
