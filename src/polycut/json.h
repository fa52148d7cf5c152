// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// A small JSON value with an insertion-ordered object and a pretty printer, for report.json.

#ifndef POLYCUT_JSON_H
#define POLYCUT_JSON_H

#include <cmath>
#include <cstdio>
#include <deque>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace polycut {

class Json
{
public:
  enum Kind { NUL, BOOL, NUMBER, INTEGER, STRING, ARRAY, OBJECT };

  Json() = default;
  Json(bool b) : kind_(BOOL), bool_(b) {}
  Json(double d) : kind_(NUMBER), number_(d) {}
  Json(int i) : kind_(INTEGER), integer_(i) {}
  Json(long i) : kind_(INTEGER), integer_(i) {}
  Json(long long i) : kind_(INTEGER), integer_(i) {}
  Json(unsigned i) : kind_(INTEGER), integer_(static_cast<long long>(i)) {}
  Json(unsigned long i) : kind_(INTEGER), integer_(static_cast<long long>(i)) {}
  Json(unsigned long long i) : kind_(INTEGER), integer_(static_cast<long long>(i)) {}
  Json(const char* s) : kind_(STRING), string_(s) {}
  Json(std::string s) : kind_(STRING), string_(std::move(s)) {}

  static Json array() { Json j; j.kind_ = ARRAY; return j; }
  static Json object() { Json j; j.kind_ = OBJECT; return j; }
  template <typename T>
  static Json array(const std::vector<T>& v)
  {
    Json j = array();
    for(const T& x : v)
      j.push_back(Json(x));
    return j;
  }

  Kind kind() const { return kind_; }

  /// object member access; inserts (keeping insertion order) when absent
  Json& operator[](const std::string& key)
  {
    if(kind_ == NUL)
      kind_ = OBJECT;
    for(auto& m : members_)
      if(m.first == key)
        return m.second;
    members_.emplace_back(key, Json());
    return members_.back().second;
  }
  bool has(const std::string& key) const
  {
    for(const auto& m : members_)
      if(m.first == key)
        return true;
    return false;
  }
  void push_back(Json v)
  {
    if(kind_ == NUL)
      kind_ = ARRAY;
    elements_.push_back(std::move(v));
  }

  void write(std::ostream& os, int indent = 0) const
  {
    const std::string pad(std::size_t(indent + 2), ' '), end_pad(std::size_t(indent), ' ');
    switch(kind_)
    {
    case NUL: os << "null"; break;
    case BOOL: os << (bool_ ? "true" : "false"); break;
    case INTEGER: os << integer_; break;
    case NUMBER:
      if(std::isfinite(number_))
      {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.10g", number_);
        os << buf;
      }
      else
        os << "null";
      break;
    case STRING: write_string(os, string_); break;
    case ARRAY:
      if(elements_.empty()) { os << "[]"; break; }
      {
        bool scalars = true;
        for(const Json& e : elements_)
          if(e.kind_ == ARRAY || e.kind_ == OBJECT)
            scalars = false;
        os << '[';
        for(std::size_t i = 0; i < elements_.size(); ++i)
        {
          if(i) os << ',';
          if(!scalars) os << '\n' << pad;
          else if(i) os << ' ';
          elements_[i].write(os, indent + 2);
        }
        if(!scalars) os << '\n' << end_pad;
        os << ']';
      }
      break;
    case OBJECT:
      if(members_.empty()) { os << "{}"; break; }
      os << '{';
      for(std::size_t i = 0; i < members_.size(); ++i)
      {
        os << (i ? ",\n" : "\n") << pad;
        write_string(os, members_[i].first);
        os << ": ";
        members_[i].second.write(os, indent + 2);
      }
      os << '\n' << end_pad << '}';
      break;
    }
  }

private:
  static void write_string(std::ostream& os, const std::string& s)
  {
    os << '"';
    for(unsigned char c : s)
    {
      switch(c)
      {
      case '"': os << "\\\""; break;
      case '\\': os << "\\\\"; break;
      case '\n': os << "\\n"; break;
      case '\t': os << "\\t"; break;
      case '\r': os << "\\r"; break;
      default:
        if(c < 0x20)
        {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          os << buf;
        }
        else
          os << c;
      }
    }
    os << '"';
  }

  Kind kind_ = NUL;
  bool bool_ = false;
  double number_ = 0.;
  long long integer_ = 0;
  std::string string_;
  std::deque<Json> elements_; // deques: references to members stay valid when others are added
  std::deque<std::pair<std::string, Json> > members_;
};

} // namespace polycut

#endif // POLYCUT_JSON_H
