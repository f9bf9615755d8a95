#pragma once
// Component types that a host process can instantiate by name.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "delta/runtime/component.hpp"
#include "delta/runtime/error.hpp"

namespace delta::runtime {

class ComponentRegistry {
 public:
  using Factory = std::function<std::unique_ptr<Component>()>;
  struct Entry {
    Factory factory;
    std::string description;
  };

  void Register(const std::string& type, Factory f, std::string description) {
    if (entries_.count(type)) throw ConfigError("component type '" + type + "' registered twice");
    entries_[type] = Entry{std::move(f), std::move(description)};
  }
  template <class T>
  void Register(const std::string& type, std::string description) {
    Register(
        type, [] { return std::make_unique<T>(); }, std::move(description));
  }
  std::unique_ptr<Component> Create(const std::string& type) const {
    auto it = entries_.find(type);
    if (it == entries_.end()) {
      std::string known;
      for (const auto& [k, v] : entries_) known += (known.empty() ? "" : ", ") + k;
      throw ConfigError("unknown component type '" + type + "' (registered: " + known + ")");
    }
    return it->second.factory();
  }
  const std::map<std::string, Entry>& entries() const { return entries_; }
  // Creates a `type` named `name` in `record` and declares it (ports, parameters, steps); nothing
  // is bound, configured or started. In place: the ports and parameters point into the record.
  void Declare(const std::string& type, const std::string& name, ComponentRecord& record) const {
    record.name = name;
    record.type = type;
    record.params = ParameterSet(name);
    record.component = Create(type);
    Declarations d(record);
    record.component->Declare(d);
  }

 private:
  std::map<std::string, Entry> entries_;
};

}  // namespace delta::runtime
