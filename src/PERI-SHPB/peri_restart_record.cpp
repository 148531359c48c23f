/* ----------------------------------------------------------------------
   PERI-SHPB: named restart records (see peri_restart_record.h)
------------------------------------------------------------------------- */

#include "peri_restart_record.h"

#include <cstring>
#include <stdexcept>

namespace PeriShpb {

namespace {

  template <class T> void put(std::string &out, const T &value)
  {
    out.append(reinterpret_cast<const char *>(&value), sizeof(T));
  }

  void put_string(std::string &out, const std::string &s)
  {
    put<std::int32_t>(out, (std::int32_t) s.size());
    out.append(s);
  }

  class Reader {
   public:
    Reader(const char *bytes, std::size_t size) : p_(bytes), end_(bytes + size) {}
    template <class T> T get()
    {
      need(sizeof(T));
      T value;
      std::memcpy(&value, p_, sizeof(T));
      p_ += sizeof(T);
      return value;
    }
    std::string get_string()
    {
      const auto n = get<std::int32_t>();
      if (n < 0) throw std::invalid_argument("restart record: negative string length");
      need((std::size_t) n);
      std::string s(p_, p_ + n);
      p_ += n;
      return s;
    }
    std::size_t count()
    {
      const auto n = get<std::int32_t>();
      if (n < 0 || (std::size_t) n > (std::size_t)(end_ - p_))
        throw std::invalid_argument("restart record: bad count");
      return (std::size_t) n;
    }

   private:
    void need(std::size_t n) const
    {
      if ((std::size_t)(end_ - p_) < n) throw std::invalid_argument("restart record: truncated");
    }
    const char *p_, *end_;
  };

}    // namespace

void RestartRecord::add(const std::string &key, const std::vector<double> &numbers,
                        const std::vector<std::string> &words)
{
  fields_.push_back({key, words, numbers});
}

const RestartRecord::Field *RestartRecord::find(const std::string &key) const
{
  for (const auto &f : fields_)
    if (f.key == key) return &f;
  return nullptr;
}

const RestartRecord::Field &RestartRecord::get(const std::string &key) const
{
  const Field *f = find(key);
  if (!f) throw std::invalid_argument("the restart record has no '" + key + "'");
  return *f;
}

double RestartRecord::number(const std::string &key) const
{
  const Field &f = get(key);
  if (f.numbers.size() != 1)
    throw std::invalid_argument("the restart record's '" + key + "' is not one number");
  return f.numbers[0];
}

std::string RestartRecord::serialise() const
{
  std::string body;
  put<std::int32_t>(body, (std::int32_t) fields_.size());
  for (const auto &f : fields_) {
    put_string(body, f.key);
    put<std::int32_t>(body, (std::int32_t) f.words.size());
    for (const auto &w : f.words) put_string(body, w);
    put<std::int32_t>(body, (std::int32_t) f.numbers.size());
    for (double v : f.numbers) put<double>(body, v);
  }
  std::string out;
  put<std::int32_t>(out, MAGIC);
  put<std::int64_t>(out, (std::int64_t)(body.size() + sizeof(std::int32_t) + sizeof(std::int64_t)));
  return out + body;
}

bool RestartRecord::recognise(const char *bytes, std::size_t available)
{
  if (available < sizeof(std::int32_t)) return false;
  std::int32_t magic;
  std::memcpy(&magic, bytes, sizeof(magic));
  return magic == MAGIC;
}

std::size_t RestartRecord::length(const char *bytes)
{
  std::int64_t n;
  std::memcpy(&n, bytes + sizeof(std::int32_t), sizeof(n));
  return (std::size_t) n;
}

RestartRecord RestartRecord::parse(const char *bytes, std::size_t size)
{
  if (!recognise(bytes, size)) throw std::invalid_argument("not a PERI-SHPB restart record");
  Reader in(bytes, size);
  in.get<std::int32_t>();
  const auto total = in.get<std::int64_t>();
  if (total < 0 || (std::size_t) total > size)
    throw std::invalid_argument("restart record: truncated");
  RestartRecord rec;
  const std::size_t nfield = in.count();
  for (std::size_t k = 0; k < nfield; k++) {
    Field f;
    f.key = in.get_string();
    const std::size_t nw = in.count();
    for (std::size_t w = 0; w < nw; w++) f.words.push_back(in.get_string());
    const std::size_t nn = in.count();
    for (std::size_t v = 0; v < nn; v++) f.numbers.push_back(in.get<double>());
    rec.fields_.push_back(std::move(f));
  }
  return rec;
}

}    // namespace PeriShpb
