#pragma once
#include <cstdio>
#include <sstream>
#include <type_traits>

#include "delta/msg/messages.hpp"

namespace delta::tools {

namespace detail {

class YamlVisitor {
 public:
  YamlVisitor(std::ostringstream& os, int indent) : os_(os), indent_(indent) {}

  template <class T>
  void Scalar(const char* name, const T& v) {
    Key(name);
    os_ << Format(v) << "\n";
  }
  template <class E>
  void Enum(const char* name, const E& v) {
    Key(name);
    os_ << msg::EnumName(v) << "\n";
  }
  template <size_t N>
  void String(const char* name, const char (&s)[N]) {
    Key(name);
    os_ << '"' << s << "\"\n";
  }
  template <class S>
  void Struct(const char* name, const S& s) {
    Key(name);
    os_ << "\n";
    msg::VisitFields(s, YamlVisitor(os_, indent_ + 2));
  }
  template <class T, size_t N>
  void Array(const char* name, const T (&a)[N]) {
    Key(name);
    if constexpr (std::is_class_v<T>) {
      os_ << "\n";
      for (size_t i = 0; i < N; ++i) {
        os_ << std::string(static_cast<size_t>(indent_ + 2), ' ') << "-\n";
        msg::VisitFields(a[i], YamlVisitor(os_, indent_ + 4));
      }
    } else {
      os_ << "[";
      for (size_t i = 0; i < N; ++i) os_ << (i ? ", " : "") << Format(a[i]);
      os_ << "]\n";
    }
  }

 private:
  void Key(const char* name) { os_ << std::string(static_cast<size_t>(indent_), ' ') << name << ": "; }
  template <class T>
  static std::string Format(const T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      return v ? "true" : "false";
    } else if constexpr (std::is_floating_point_v<T>) {
      char b[32];
      std::snprintf(b, sizeof b, "%.9g", static_cast<double>(v));
      return b;
    } else if constexpr (std::is_enum_v<T>) {
      return std::string(msg::EnumName(v));
    } else {
      return std::to_string(+v);
    }
  }
  std::ostringstream& os_;
  int indent_;
};

}  // namespace detail

template <class T>
std::string ToYaml(const T& m) {
  std::ostringstream os;
  msg::VisitFields(m, detail::YamlVisitor(os, 0));
  return os.str();
}

}  // namespace delta::tools
