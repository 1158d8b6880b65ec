// numpy <-> celkit images (arrays.hpp).
#include "arrays.hpp"

#include <algorithm>
#include <cstring>

namespace celkit::python {

namespace {

// The array with its kind checked, as float32 or uint8, C-contiguous.
template <class T>
py::array_t<T, py::array::c_style> checked(const py::handle& object, const char* what)
{
    if (!py::isinstance<py::array>(object) && !py::isinstance<py::list>(object) && !py::isinstance<py::tuple>(object))
        throw py::type_error(std::string(what) + ": expected a numpy array, got " +
                             std::string(py::str(py::type::of(object).attr("__name__"))));
    const py::array any = py::array::ensure(object);
    if (!any) throw py::type_error(std::string(what) + ": cannot be read as an array");
    const char kind = any.dtype().kind();
    if (kind != 'b' && kind != 'i' && kind != 'u' && kind != 'f')
        throw py::type_error(std::string(what) + ": dtype " + std::string(py::str(any.dtype())) +
                             " is not a real number type (bool, integers or floats)");
    if (any.ndim() != 2 && any.ndim() != 3)
        throw py::value_error(std::string(what) + ": expected H x W or H x W x C, got " + std::to_string(any.ndim()) +
                              " dimensions");
    if (any.ndim() == 3 && (any.shape(2) < 1 || any.shape(2) > 4))
        throw py::value_error(std::string(what) + ": " + std::to_string(any.shape(2)) + " channels (1-4 allowed)");
    if (any.shape(0) < 1 || any.shape(1) < 1) throw py::value_error(std::string(what) + ": the array is empty");
    if (any.shape(0) > 65536 || any.shape(1) > 65536)
        throw py::value_error(std::string(what) + ": more than 65536 pixels per side");
    return py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(any);
}

}  // namespace

ImageF image_from(const py::handle& object, const char* what)
{
    const auto a = checked<float>(object, what);
    const int h = static_cast<int>(a.shape(0)), w = static_cast<int>(a.shape(1));
    const int c = a.ndim() == 3 ? static_cast<int>(a.shape(2)) : 1;
    ImageF image(w, h, c);
    const float* src = a.data();
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int k = 0; k < c; ++k) image.at(x, y, k) = src[(static_cast<std::size_t>(y) * w + x) * c + k];
    return image;
}

ImageU8 mask_from(const py::handle& object, const char* what)
{
    const py::array any = py::array::ensure(object);
    if (any && any.dtype().kind() == 'f')
        throw py::type_error(std::string(what) + ": a mask is bool or integer (non-zero marks a feature), not " +
                             std::string(py::str(any.dtype())));
    const ImageF image = image_from(object, what);
    if (image.channels() != 1) throw py::value_error(std::string(what) + ": a mask has one channel (H x W)");
    ImageU8 mask(image.width(), image.height(), 1);
    std::transform(image.data().begin(), image.data().end(), mask.data().begin(),
                   [](float v) { return static_cast<std::uint8_t>(v != 0.0f); });
    return mask;
}

namespace {

template <class T>
py::array_t<T> to_array_of(const Image<T>& image)
{
    const py::ssize_t h = image.height(), w = image.width(), c = image.channels();
    py::array_t<T> out = c == 1 ? py::array_t<T>({h, w}) : py::array_t<T>({h, w, c});
    T* dst = out.mutable_data();
    for (py::ssize_t y = 0; y < h; ++y)
        for (py::ssize_t x = 0; x < w; ++x)
            for (py::ssize_t k = 0; k < c; ++k)
                dst[(y * w + x) * c + k] = image.at(static_cast<int>(x), static_cast<int>(y), static_cast<int>(k));
    return out;
}

}  // namespace

py::array_t<float> to_array(const ImageF& image) { return to_array_of(image); }
py::array_t<std::int32_t> to_array(const ImageI32& image) { return to_array_of(image); }
py::array_t<std::uint8_t> to_array(const ImageU8& image) { return to_array_of(image); }

}  // namespace celkit::python
