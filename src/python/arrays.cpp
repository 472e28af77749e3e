// python/arrays: a film's planes as NumPy arrays without a copy — views whose base is a capsule
// holding the film alive; see bindings.h.
#include "python/bindings.h"

namespace zs::python {

py::array film_array(const std::shared_ptr<const Film>& owner, const float* data,
                     std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides) {
  // The capsule owns one reference to the film; NumPy drops it with the last view.
  auto* keep = new std::shared_ptr<const Film>(owner);
  py::capsule base(keep, [](void* p) { delete static_cast<std::shared_ptr<const Film>*>(p); });
  py::array view(py::dtype::of<float>(), std::move(shape), std::move(strides), data, base);
  // The film is a render's result: read it, copy() to edit.
  view.attr("setflags")(py::arg("write") = false);
  return view;
}

py::dict film_arrays(std::shared_ptr<const Film> film) {
  if (film->planes() != FilmPlanes::all())
    throw Error(SourceLoc{}, "a film without all its planes has no arrays", ErrorKind::runtime);
  const py::ssize_t w = film->width(), h = film->height();
  constexpr py::ssize_t f = sizeof(float);
  // Film stores row-major planes, pixel (0, 0) at the top left (image/film.h): array[y, x].
  // RGBA is four floats per pixel, so rgb and alpha are strided views of the one plane.
  const float* rgba = film->rgba(0, 0).data();
  py::dict out;
  out["rgb"] = film_array(film, rgba, {h, w, 3}, {4 * f * w, 4 * f, f});
  out["alpha"] = film_array(film, rgba + 3, {h, w}, {4 * f * w, 4 * f});
  Film& planes = const_cast<Film&>(*film);  // the non-const accessors give the plane's address
  out["depth"] = film_array(film, &planes.depth(0, 0), {h, w}, {f * w, f});
  out["normal"] = film_array(film, planes.normal(0, 0).data(), {h, w, 3}, {3 * f * w, 3 * f, f});
  out["evaluations"] = film_array(film, &planes.evals(0, 0), {h, w}, {f * w, f});
  out["steps"] = film_array(film, &planes.steps(0, 0), {h, w}, {f * w, f});
  out["unresolved"] = film_array(film, &planes.unresolved(0, 0), {h, w}, {f * w, f});
  return out;
}

}  // namespace zs::python
