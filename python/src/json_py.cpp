// nlohmann::json -> Python objects (for metrics.json / table2.json parity with the CLI).
#include "bindings.hpp"

namespace fxsmc::py_bind {

py::object to_py(const nlohmann::json& j) {
  using T = nlohmann::json::value_t;
  switch (j.type()) {
    case T::null:
      return py::none();
    case T::boolean:
      return py::bool_(j.get<bool>());
    case T::number_integer:
      return py::int_(j.get<std::int64_t>());
    case T::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case T::number_float:
      return py::float_(j.get<double>());
    case T::string:
      return py::str(j.get_ref<const std::string&>());
    case T::array: {
      py::list l;
      for (const auto& e : j) l.append(to_py(e));
      return l;
    }
    case T::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = to_py(v);
      return d;
    }
    default:
      break;  // binary / discarded: never produced by fxsmc's writers
  }
  throw std::runtime_error("fxsmc: unexpected JSON value type");
}

}  // namespace fxsmc::py_bind
