/* -*- c++ -*- ----------------------------------------------------------
   PERI-SHPB: peridynamic SHPB simulation of brittle ceramics (LAMMPS plugin)

   A restart record that names what it holds: a list of fields, each a key with numbers and
   words (e.g. key "gc 1 1", words {"linear"}, numbers {27.13, 43.8}), so that a reader finds
   a sub-model by its name and its coefficients by their count instead of by position.
   Serialised as bytes that begin with a magic number (older positional records never do) and
   the record's length. Nothing here depends on LAMMPS (tests/unit/test_peri_restart_record.cpp).
------------------------------------------------------------------------- */

#ifndef PERI_SHPB_PERI_RESTART_RECORD_H
#define PERI_SHPB_PERI_RESTART_RECORD_H

#include <cstdint>
#include <string>
#include <vector>

namespace PeriShpb {

class RestartRecord {
 public:
  static constexpr std::int32_t MAGIC = 0x52485350;    // "PSHR"

  struct Field {
    std::string key;
    std::vector<std::string> words;
    std::vector<double> numbers;
  };

  void add(const std::string &key, const std::vector<double> &numbers,
           const std::vector<std::string> &words = {});
  void add(const std::string &key, double number) { add(key, std::vector<double>{number}); }

  // nullptr if there is no such field
  const Field *find(const std::string &key) const;
  // the field, or std::invalid_argument naming the key
  const Field &get(const std::string &key) const;
  double number(const std::string &key) const;
  const std::vector<Field> &fields() const { return fields_; }

  // bytes: MAGIC, total length, field count, then per field the key, the words and the
  // numbers, each preceded by its count
  std::string serialise() const;
  // true if the bytes start with MAGIC (a record of this kind, not an older positional one)
  static bool recognise(const char *bytes, std::size_t available);
  // length of the record that starts at bytes (from its header)
  static std::size_t length(const char *bytes);
  // std::invalid_argument if the bytes are not a complete record
  static RestartRecord parse(const char *bytes, std::size_t size);

 private:
  std::vector<Field> fields_;
};

}    // namespace PeriShpb

#endif
