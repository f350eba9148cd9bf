// VectorArchive: the numeric fields of a scenario (or of any struct with a Serialize() field list)
// by name, mapped to and from a vector — for gain tuners, Monte Carlo samplers and studies that
// vary a scenario without writing numbers as text.
//
//   ScenarioSpec spec = Scenario::Load("scenarios/default.yaml").spec();
//   VectorArchive va(spec, {{"controllers[0].kp"}, {"initial_state.position[2]", 0.0, 10.0}});
//   Eigen::VectorXd x = va.Get(spec);   // kp[0..5], position[2]
//   x[0] *= 2.0;
//   va.Set(x, &spec);
//   Scenario edited = Scenario::FromSpec(spec);
//
// A field's name is its key path in the scenario format: `controllers[0].kp[3]`,
// `simulation.dt`, `perturbation.fraction`, `controllers[1].gains.m[0]`,
// `environment.current.velocity[0]`, `reference.trajectory.radius`. A registry's spec (a
// controller, current, disturbance, actuation or trajectory type) contributes the fields of the
// type it holds; its type is not a field. Vectors (Vector3, Vector6, lists of numbers) and ranges
// ([min, max]) are expanded element by element, maps by key (`actuation.limits.surge[1]`); an
// optional field is a field only
// while it holds a value; integers, booleans, strings and enums are not (they are not
// continuous).
#pragma once

#include <Eigen/Core>

#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "uvtrack/common/error.hpp"
#include "uvtrack/common/types.hpp"
#include "uvtrack/scenario/scenario.hpp"

namespace uvtrack::scenario {

namespace internal {

/// An archive that records the address of every numeric scalar, with its key path.
class FieldCollector {
 public:
  using Fields = std::vector<std::pair<std::string, double*>>;
  FieldCollector(std::string prefix, Fields* out) : prefix_(std::move(prefix)), out_(out) {}

  template <class T>
  void Visit(const char* key, T* value, bool = false) {
    Collect(prefix_.empty() ? std::string(key) : prefix_ + "." + key, value);
  }
  template <class... Ts>
  void VisitInlineVariant(std::variant<Ts...>* v) {
    std::visit([&](auto& alt) { alt.Serialize(this); }, *v);
  }

  template <class T>
  void Collect(const std::string& path, T* v) {
    if constexpr (std::is_same_v<T, double>) {
      out_->emplace_back(path, v);
    } else if constexpr (std::is_same_v<T, Vector3> || std::is_same_v<T, Vector6>) {
      for (int i = 0; i < v->size(); ++i) out_->emplace_back(path + "[" + std::to_string(i) + "]", &(*v)[i]);
    } else if constexpr (std::is_same_v<T, Range>) {  // written [min, max]
      out_->emplace_back(path + "[0]", &v->min);
      out_->emplace_back(path + "[1]", &v->max);
    } else if constexpr (requires { typename T::key_type; typename T::mapped_type; }) {  // std::map by name
      if constexpr (std::is_same_v<typename T::key_type, std::string>) {
        for (auto& [k, x] : *v) Collect(path + "." + k, &x);
      }
    } else if constexpr (requires { typename T::value_type; v->has_value(); }) {  // std::optional
      if (v->has_value()) Collect(path, &**v);
    } else if constexpr (requires { v->size(); (*v)[0]; typename T::allocator_type; } &&
                         !std::is_same_v<T, std::string>) {  // std::vector
      for (std::size_t i = 0; i < v->size(); ++i) Collect(path + "[" + std::to_string(i) + "]", &(*v)[i]);
    } else if constexpr (requires { std::variant_size<T>::value; }) {  // a registry's spec: the held type's fields
      std::visit(
          [&](auto& alt) {
            FieldCollector sub(path, out_);
            alt.Serialize(&sub);
          },
          *v);
    } else if constexpr (requires(FieldCollector* a) { v->Serialize(a); }) {
      FieldCollector sub(path, out_);
      v->Serialize(&sub);
    }
    // Anything else (int, bool, strings, enums) is not a continuous field.
  }

 private:
  std::string prefix_;
  Fields* out_;
};

template <class T>
FieldCollector::Fields CollectFields(T* value) {
  FieldCollector::Fields fields;
  FieldCollector c("", &fields);
  value->Serialize(&c);
  return fields;
}

}  // namespace internal

class VectorArchive {
 public:
  struct Field {
    std::string name;  ///< a scalar's key path, or a prefix selecting every scalar below it
    double lower = -std::numeric_limits<double>::infinity();
    double upper = std::numeric_limits<double>::infinity();
  };

  /// Every numeric field of `value`, in visiting order.
  template <class T>
  static std::vector<std::string> Names(const T& value) {
    T copy = value;
    std::vector<std::string> names;
    for (const auto& f : internal::CollectFields(&copy)) names.push_back(f.first);
    return names;
  }

  /// Selects fields of `value` by name. A name selects the scalar of that key path or every scalar
  /// below it (`controllers[0].kp` selects kp[0..5], each with the Field's bounds). Throws
  /// uvtrack::Error naming an unknown field, a field selected twice, or lower > upper.
  template <class T>
  VectorArchive(const T& value, const std::vector<Field>& selection) {
    Select(Names(value), selection);
  }

  const std::vector<std::string>& names() const { return names_; }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  int size() const { return static_cast<int>(names_.size()); }

  /// The selected fields' values.
  template <class T>
  Eigen::VectorXd Get(const T& value) const {
    T copy = value;
    const auto fields = Bind(&copy);
    Eigen::VectorXd x(size());
    for (int i = 0; i < size(); ++i) x[i] = *fields[static_cast<std::size_t>(i)];
    return x;
  }

  /// Writes x into the selected fields of *value. Throws uvtrack::Error on a wrong size or a
  /// non-finite entry; bounds are not enforced here (Clamp does that).
  template <class T>
  void Set(const Eigen::VectorXd& x, T* value) const {
    if (x.size() != size()) {
      throw Error("VectorArchive: expected " + std::to_string(size()) + " values, got " + std::to_string(x.size()));
    }
    const auto fields = Bind(value);
    for (int i = 0; i < size(); ++i) {
      if (!std::isfinite(x[i])) throw Error::ForKey(names_[static_cast<std::size_t>(i)], "value must be finite");
      *fields[static_cast<std::size_t>(i)] = x[i];
    }
  }

  /// x clamped into [lower, upper].
  Eigen::VectorXd Clamp(const Eigen::VectorXd& x) const { return x.cwiseMax(lower_).cwiseMin(upper_); }

 private:
  void Select(const std::vector<std::string>& all, const std::vector<Field>& selection);

  template <class T>
  std::vector<double*> Bind(T* value) const {
    const auto fields = internal::CollectFields(value);
    std::vector<double*> out;
    out.reserve(names_.size());
    for (const std::string& n : names_) {
      double* p = nullptr;
      for (const auto& f : fields) {
        if (f.first == n) {
          p = f.second;
          break;
        }
      }
      if (!p) throw Error::ForKey(n, "VectorArchive: the field no longer exists in this value");
      out.push_back(p);
    }
    return out;
  }

  std::vector<std::string> names_;
  Eigen::VectorXd lower_, upper_;
};

}  // namespace uvtrack::scenario
