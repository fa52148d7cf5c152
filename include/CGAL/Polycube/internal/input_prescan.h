// Copyright (c) 2026 CGAL Polycube contributors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Author(s) : CGAL Polycube team
//
// Undocumented helpers of read_input_mesh.h: cheap checks of a mesh file's header against the
// file size (done before any CGAL reader is called, so that no reader allocates from an
// untrusted count), and a line-based diagnosis of OFF files that a CGAL reader refused.
// Each function returns an empty problem when it found nothing wrong.

#ifndef CGAL_POLYCUBE_INTERNAL_INPUT_PRESCAN_H
#define CGAL_POLYCUBE_INTERNAL_INPUT_PRESCAN_H

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace CGAL {
namespace Polycube {
namespace internal {

// mirrors Input_error::Kind (read_input_mesh.h); kept as int here to avoid a circular include
struct Input_problem
{
  int kind = 0; // 0: no problem
  std::string message;
  explicit operator bool() const { return kind != 0; }
};

// kinds (same values as Input_error::Kind)
enum Input_problem_kind
{
  IPK_NONE = 0, IPK_CANNOT_OPEN, IPK_EMPTY, IPK_UNSUPPORTED_FORMAT, IPK_MALFORMED, IPK_TRUNCATED,
  IPK_HEADER_COUNTS, IPK_INDEX_OUT_OF_RANGE, IPK_NON_FINITE
};

inline Input_problem make_problem(int kind, const std::string& msg)
{
  Input_problem p;
  p.kind = kind;
  p.message = msg;
  return p;
}

inline std::string printable_prefix(const std::string& s, std::size_t n = 40)
{
  std::string out;
  for(char c : s.substr(0, n))
    out += (std::isprint(static_cast<unsigned char>(c)) ? c : '?');
  if(s.size() > n) out += "...";
  return out;
}

// reads at most max_bytes from the start of the file
inline std::string read_file_prefix(const std::string& path, std::size_t max_bytes)
{
  std::ifstream in(path, std::ios::binary);
  std::string buf(max_bytes, '\0');
  in.read(&buf[0], static_cast<std::streamsize>(max_bytes));
  buf.resize(static_cast<std::size_t>(in.gcount()));
  return buf;
}

// parses a non-negative decimal integer token; false on anything else or on overflow
inline bool parse_count(const std::string& tok, unsigned long long& value)
{
  if(tok.empty() || tok.size() > 20) return false;
  for(char c : tok)
    if(!std::isdigit(static_cast<unsigned char>(c))) return false;
  errno = 0;
  value = std::strtoull(tok.c_str(), nullptr, 10);
  return errno == 0;
}

// ---------------------------------------------------------------------------------------------
// OFF

struct Off_header
{
  bool binary = false;
  unsigned long long vertices = 0, faces = 0;
};

// Tokenizes `text` (OFF syntax: '#' starts a comment up to the end of the line). Stops after
// max_tokens tokens; `end_offset` is the offset just after the last token read.
inline std::vector<std::string> off_tokens(const std::string& text, std::size_t max_tokens,
                                           std::size_t& end_offset)
{
  std::vector<std::string> toks;
  std::size_t i = 0, n = text.size();
  end_offset = 0;
  while(i < n && toks.size() < max_tokens)
  {
    char c = text[i];
    if(c == '#') { while(i < n && text[i] != '\n') ++i; continue; }
    if(std::isspace(static_cast<unsigned char>(c))) { ++i; continue; }
    std::size_t b = i;
    while(i < n && !std::isspace(static_cast<unsigned char>(text[i])) && text[i] != '#') ++i;
    toks.push_back(text.substr(b, i - b));
    end_offset = i;
  }
  return toks;
}

inline bool is_off_keyword(const std::string& t)
{
  // [ST][C][N][4][n]OFF
  if(t.size() < 3 || t.compare(t.size() - 3, 3, "OFF") != 0) return false;
  for(std::size_t i = 0; i + 3 < t.size(); ++i)
    if(std::string("STCN4n").find(t[i]) == std::string::npos) return false;
  return true;
}

// Checks the OFF header and that the claimed counts fit in the file.
inline Input_problem prescan_off(const std::string& path, unsigned long long file_size, Off_header& h)
{
  const std::string head = read_file_prefix(path, 4096);
  std::size_t end = 0;
  std::vector<std::string> t = off_tokens(head, 6, end);
  if(t.empty())
    return make_problem(IPK_EMPTY, "empty mesh file: no OFF header, only blanks or comments");
  std::size_t k = 0;
  bool has_dimension = false;
  if(is_off_keyword(t[0]))
  {
    has_dimension = (t[0].find('n') != std::string::npos);
    ++k;
    if(k < t.size() && t[k] == "BINARY") { h.binary = true; ++k; }
    if(has_dimension) ++k; // nOFF: the dimension comes first
  }
  else
  {
    unsigned long long dummy;
    if(!parse_count(t[0], dummy))
      return make_problem(IPK_MALFORMED, "not an OFF file: expected the 'OFF' keyword, found '"
                                         + printable_prefix(t[0]) + "'");
  }
  if(h.binary)
    return make_problem(IPK_UNSUPPORTED_FORMAT, "unsupported format: binary OFF ('OFF BINARY') is not read; "
                                                "convert the mesh to ASCII OFF, OBJ, PLY or STL");
  if(k + 2 > t.size())
    return make_problem(IPK_MALFORMED, "malformed OFF header: the vertex and face counts are missing");
  if(!parse_count(t[k], h.vertices) || !parse_count(t[k + 1], h.faces))
    return make_problem(IPK_MALFORMED, "malformed OFF header: counts '" + printable_prefix(t[k]) + " "
                                       + printable_prefix(t[k + 1]) + "' are not non-negative integers");
  // offset after "nv nf" (the edge count, when present, is at most a few bytes)
  std::size_t end2 = 0;
  off_tokens(head, k + 2, end2);
  const unsigned long long body = file_size > end2 ? file_size - end2 : 0;
  // each vertex needs >= 6 bytes ("x y z\n"), each face >= 2 bytes
  if(h.vertices > body || h.faces > body || 6 * h.vertices + 2 * h.faces > body)
  {
    std::ostringstream os;
    os << "header counts exceed the file size: the OFF header claims " << h.vertices << " vertices and "
       << h.faces << " faces, but only " << body << " bytes follow it";
    if(h.vertices <= body && h.faces <= body) os << " (at least " << 6 * h.vertices + 2 * h.faces << " needed)";
    return make_problem(IPK_HEADER_COUNTS, os.str());
  }
  return Input_problem();
}

inline bool parse_double_token(const std::string& tok, double& v)
{
  const char* b = tok.c_str();
  char* e = nullptr;
  v = std::strtod(b, &e);
  return e != b && *e == '\0';
}

inline bool parse_long_token(const std::string& tok, long long& v)
{
  const char* b = tok.c_str();
  char* e = nullptr;
  errno = 0;
  v = std::strtoll(b, &e, 10);
  return e != b && *e == '\0' && errno == 0;
}

// Line-based diagnosis of an ASCII OFF file (run only after a CGAL reader failed, to say where).
inline Input_problem diagnose_off(const std::string& path)
{
  std::ifstream in(path);
  if(!in) return make_problem(IPK_CANNOT_OPEN, "cannot open the file");
  std::string line;
  std::size_t lineno = 0;
  auto next_tokens = [&](std::vector<std::string>& toks) -> bool {
    while(std::getline(in, line))
    {
      ++lineno;
      std::string::size_type c = line.find('#');
      if(c != std::string::npos) line.erase(c);
      std::istringstream ls(line);
      toks.clear();
      std::string tok;
      while(ls >> tok) toks.push_back(tok);
      if(!toks.empty()) return true;
    }
    return false;
  };
  std::vector<std::string> toks, header;
  // header: keyword + counts, possibly on several lines
  while(header.size() < 4 && next_tokens(toks))
  {
    header.insert(header.end(), toks.begin(), toks.end());
    if(!is_off_keyword(header[0]) && header.size() >= 3) break;
  }
  std::size_t k = (!header.empty() && is_off_keyword(header[0])) ? 1 : 0;
  if(k == 1 && header[0].find('n') != std::string::npos) ++k;
  if(header.size() < k + 2) return Input_problem();
  if(header[k] == "BINARY") return Input_problem();
  long long nv = 0, nf = 0;
  if(!parse_long_token(header[k], nv) || !parse_long_token(header[k + 1], nf)) return Input_problem();
  const std::size_t dim = (header[0].find('4') != std::string::npos) ? 4 : 3;
  for(long long i = 0; i < nv; ++i)
  {
    if(!next_tokens(toks))
      return make_problem(IPK_TRUNCATED, "file ends early: it holds " + std::to_string(i) + " of the "
                                         + std::to_string(nv) + " vertices its header claims");
    if(toks.size() < dim)
      return make_problem(IPK_MALFORMED, "malformed vertex " + std::to_string(i) + ": "
                                         + std::to_string(toks.size()) + " coordinates (line "
                                         + std::to_string(lineno) + ")");
    for(std::size_t c = 0; c < dim; ++c)
    {
      double v;
      if(!parse_double_token(toks[c], v))
        return make_problem(IPK_MALFORMED, "malformed vertex " + std::to_string(i) + ": '"
                                           + printable_prefix(toks[c]) + "' is not a number (line "
                                           + std::to_string(lineno) + ")");
      if(!std::isfinite(v))
        return make_problem(IPK_NON_FINITE, std::string("non-finite coordinate: vertex ") + std::to_string(i)
                                            + " has coordinate '" + printable_prefix(toks[c]) + "' ("
                                            + (std::isnan(v) ? "NaN" : "infinite") + ", line "
                                            + std::to_string(lineno) + ")");
    }
  }
  for(long long f = 0; f < nf; ++f)
  {
    if(!next_tokens(toks))
      return make_problem(IPK_TRUNCATED, "file ends early: it holds " + std::to_string(f) + " of the "
                                         + std::to_string(nf) + " faces its header claims");
    long long n = 0;
    if(!parse_long_token(toks[0], n) || n < 0)
      return make_problem(IPK_MALFORMED, "malformed face " + std::to_string(f) + ": '"
                                         + printable_prefix(toks[0]) + "' is not a vertex count (line "
                                         + std::to_string(lineno) + ")");
    if(toks.size() < std::size_t(n) + 1)
      return make_problem(IPK_MALFORMED, "malformed face " + std::to_string(f) + ": " + std::to_string(n)
                                         + " vertices announced, " + std::to_string(toks.size() - 1)
                                         + " given (line " + std::to_string(lineno) + ")");
    for(long long j = 1; j <= n; ++j)
    {
      long long idx = 0;
      if(!parse_long_token(toks[std::size_t(j)], idx))
        return make_problem(IPK_MALFORMED, "malformed face " + std::to_string(f) + ": '"
                                           + printable_prefix(toks[std::size_t(j)])
                                           + "' is not a vertex index (line " + std::to_string(lineno) + ")");
      if(idx < 0)
        return make_problem(IPK_INDEX_OUT_OF_RANGE, "negative vertex index: face " + std::to_string(f)
                                                    + " refers to vertex " + std::to_string(idx) + " (line "
                                                    + std::to_string(lineno) + ")");
      if(idx >= nv)
        return make_problem(IPK_INDEX_OUT_OF_RANGE, "vertex index out of range: face " + std::to_string(f)
                                                    + " refers to vertex " + std::to_string(idx)
                                                    + ", but there are only " + std::to_string(nv)
                                                    + " vertices (line " + std::to_string(lineno) + ")");
    }
  }
  return Input_problem();
}

// ---------------------------------------------------------------------------------------------
// STL

inline Input_problem prescan_stl(const std::string& path, unsigned long long file_size)
{
  const std::string head = read_file_prefix(path, 1024);
  std::size_t b = 0;
  while(b < head.size() && std::isspace(static_cast<unsigned char>(head[b]))) ++b;
  const bool starts_with_solid = head.compare(b, 5, "solid") == 0;
  if(file_size >= 84)
  {
    const unsigned char* c = reinterpret_cast<const unsigned char*>(head.data() + 80);
    const unsigned long long n = std::uint32_t(c[0]) | (std::uint32_t(c[1]) << 8)
                                 | (std::uint32_t(c[2]) << 16) | (std::uint32_t(c[3]) << 24);
    if(84 + 50 * n == file_size)
      return Input_problem(); // consistent binary STL
    if(!starts_with_solid)
    {
      std::ostringstream os;
      os << "header counts exceed the file size: binary STL header claims " << n << " triangles ("
         << 84 + 50 * n << " bytes), but the file has " << file_size << " bytes";
      return make_problem(IPK_HEADER_COUNTS, os.str());
    }
  }
  if(!starts_with_solid)
    return make_problem(IPK_MALFORMED, "not an STL file: " + std::to_string(file_size)
                                       + " bytes, too short for a binary STL and not starting with 'solid'");
  // ASCII STL: line-based, no counts; the CGAL reader checks the syntax
  return Input_problem();
}

// ---------------------------------------------------------------------------------------------
// PLY

inline std::size_t ply_type_size(const std::string& t)
{
  if(t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if(t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if(t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if(t == "double" || t == "float64") return 8;
  return 0;
}

struct Ply_property
{
  bool is_list = false;
  std::size_t size = 0;       // fixed property: its size; list: the size of one item
  std::size_t count_size = 0; // list: the size of the count
  bool count_signed = false;
};

struct Ply_element
{
  std::string name;
  unsigned long long count = 0;
  std::vector<Ply_property> properties;
  std::size_t fixed_bytes() const
  {
    std::size_t b = 0;
    for(const Ply_property& p : properties) b += p.is_list ? p.count_size : p.size;
    return b;
  }
  bool has_list() const
  {
    for(const Ply_property& p : properties) if(p.is_list) return true;
    return false;
  }
};

// Checks the PLY header, that the element counts fit in the file, and then streams through the
// body (O(1) memory) checking that every list count fits in what is left of the file, so that the
// CGAL reader never resizes a list from an untrusted count.
inline Input_problem prescan_ply(const std::string& path, unsigned long long file_size)
{
  std::ifstream in(path, std::ios::binary);
  if(!in) return make_problem(IPK_CANNOT_OPEN, "cannot open the file");
  std::string line;
  auto get = [&](std::string& l) -> bool {
    l.clear();
    char ch;
    while(in.get(ch))
    {
      if(ch == '\n') break;
      l += ch;
      if(l.size() > 65536) return false;
    }
    if(!l.empty() && l.back() == '\r') l.pop_back();
    return bool(in) || !l.empty();
  };
  if(!get(line) || line != "ply")
    return make_problem(IPK_MALFORMED, "not a PLY file: the first line is '" + printable_prefix(line)
                                       + "' instead of 'ply'");
  std::vector<Ply_element> elements;
  std::string format;
  bool ended = false;
  for(int lines = 0; lines < 100000 && get(line); ++lines)
  {
    std::istringstream ls(line);
    std::string w;
    ls >> w;
    if(w == "format") ls >> format;
    else if(w == "element")
    {
      Ply_element e;
      std::string cnt;
      ls >> e.name >> cnt;
      if(!parse_count(cnt, e.count))
        return make_problem(IPK_MALFORMED, "malformed PLY header: element '" + printable_prefix(e.name)
                                           + "' has count '" + printable_prefix(cnt) + "'");
      elements.push_back(e);
    }
    else if(w == "property")
    {
      if(elements.empty())
        return make_problem(IPK_MALFORMED, "malformed PLY header: property before any element");
      std::string t;
      ls >> t;
      Ply_property p;
      if(t == "list")
      {
        std::string ct, it;
        ls >> ct >> it;
        p.is_list = true;
        p.count_size = ply_type_size(ct);
        p.count_signed = (ct == "char" || ct == "short" || ct == "int" || ct == "int8" || ct == "int16" || ct == "int32");
        p.size = ply_type_size(it);
        if(p.count_size == 0 || p.size == 0 || ct == "float" || ct == "double" || ct == "float32" || ct == "float64")
          return make_problem(IPK_MALFORMED, "malformed PLY header: bad list property types '" + printable_prefix(ct)
                                             + " " + printable_prefix(it) + "'");
      }
      else
      {
        p.size = ply_type_size(t);
        if(p.size == 0)
          return make_problem(IPK_MALFORMED, "malformed PLY header: unknown property type '" + printable_prefix(t) + "'");
      }
      elements.back().properties.push_back(p);
    }
    else if(w == "end_header") { ended = true; break; }
  }
  if(!ended)
    return make_problem(IPK_MALFORMED, "malformed PLY header: no 'end_header' line");
  const bool ascii = (format == "ascii");
  const bool big_endian = (format == "binary_big_endian");
  if(!ascii && !big_endian && format != "binary_little_endian")
    return make_problem(IPK_MALFORMED, "malformed PLY header: unknown format '" + printable_prefix(format) + "'");
  const unsigned long long header_bytes = static_cast<unsigned long long>(in.tellg());
  const unsigned long long body = file_size > header_bytes ? file_size - header_bytes : 0;
  bool has_vertex = false, has_face = false;
  for(const Ply_element& e : elements)
  {
    if(e.name == "vertex") has_vertex = true;
    if(e.name == "face" && e.count > 0) has_face = true;
  }
  std::ostringstream claims;
  for(const Ply_element& e : elements) claims << (claims.tellp() > 0 ? ", " : "") << e.count << " " << e.name;
  if(!has_vertex || !has_face)
    return make_problem(IPK_MALFORMED, std::string("not a surface mesh: the PLY file has no ")
                                       + (has_vertex ? "'face'" : "'vertex'") + " element (it declares "
                                       + (elements.empty() ? std::string("no elements") : claims.str()) + ")");
  unsigned long long needed = 0;
  for(const Ply_element& e : elements)
  {
    const unsigned long long per = ascii ? 2 * std::max<std::size_t>(e.properties.size(), 1)
                                         : std::max<std::size_t>(e.fixed_bytes(), 1);
    if(e.count > body || per * e.count > body) { needed = body + 1; break; }
    needed += per * e.count;
    if(needed > body) break;
  }
  if(needed > body)
    return make_problem(IPK_HEADER_COUNTS, "header counts exceed the file size: the PLY header claims "
                                           + claims.str() + ", but only " + std::to_string(body)
                                           + " bytes follow it");

  // stream through the body
  auto truncated = [&](const Ply_element& e, unsigned long long i) {
    return make_problem(IPK_TRUNCATED, "file ends early: it holds " + std::to_string(i) + " of the "
                                       + std::to_string(e.count) + " '" + printable_prefix(e.name)
                                       + "' elements its PLY header claims");
  };
  auto bad_list = [&](const Ply_element& e, unsigned long long i, long long c) {
    return make_problem(IPK_HEADER_COUNTS, "list size exceeds the file size: '" + printable_prefix(e.name) + "' "
                                           + std::to_string(i) + " announces a list of " + std::to_string(c)
                                           + " items, more than the rest of the file can hold");
  };
  for(const Ply_element& e : elements)
  {
    if(!ascii && !e.has_list())
    {
      in.seekg(static_cast<std::streamoff>(e.count * e.fixed_bytes()), std::ios::cur);
      if(!in || static_cast<unsigned long long>(in.tellg()) > file_size) return truncated(e, 0);
      continue;
    }
    for(unsigned long long i = 0; i < e.count; ++i)
      for(const Ply_property& p : e.properties)
      {
        if(ascii)
        {
          std::string tok;
          if(!(in >> tok)) return truncated(e, i);
          if(!p.is_list) continue;
          long long c = 0;
          if(!parse_long_token(tok, c) || c < 0)
            return make_problem(IPK_MALFORMED, "malformed PLY body: '" + printable_prefix(e.name) + "' "
                                               + std::to_string(i) + " has list size '" + printable_prefix(tok) + "'");
          const unsigned long long left = file_size - static_cast<unsigned long long>(in.tellg());
          if(static_cast<unsigned long long>(c) > left / 2 + 1) return bad_list(e, i, c);
          for(long long k = 0; k < c; ++k)
            if(!(in >> tok)) return truncated(e, i);
        }
        else if(!p.is_list)
          in.ignore(static_cast<std::streamsize>(p.size));
        else
        {
          unsigned char b[8] = {0, 0, 0, 0, 0, 0, 0, 0};
          in.read(reinterpret_cast<char*>(b), static_cast<std::streamsize>(p.count_size));
          if(!in) return truncated(e, i);
          unsigned long long u = 0;
          for(std::size_t k = 0; k < p.count_size; ++k)
            u |= static_cast<unsigned long long>(b[big_endian ? p.count_size - 1 - k : k]) << (8 * k);
          long long c = static_cast<long long>(u);
          if(p.count_signed && (u >> (8 * p.count_size - 1)) != 0)
            c = static_cast<long long>(u) - (1LL << (8 * p.count_size)); // negative
          if(c < 0)
            return make_problem(IPK_MALFORMED, "malformed PLY body: '" + printable_prefix(e.name) + "' "
                                               + std::to_string(i) + " has a negative list size");
          const unsigned long long left = file_size - static_cast<unsigned long long>(in.tellg());
          if(static_cast<unsigned long long>(c) * p.size > left) return bad_list(e, i, c);
          in.ignore(static_cast<std::streamsize>(static_cast<unsigned long long>(c) * p.size));
        }
        if(!in) return truncated(e, i);
      }
  }
  return Input_problem();
}

} // namespace internal
} // namespace Polycube
} // namespace CGAL

#endif // CGAL_POLYCUBE_INTERNAL_INPUT_PRESCAN_H
