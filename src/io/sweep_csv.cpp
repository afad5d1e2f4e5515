#include "io/sweep_csv.hpp"

#include "simulation/metric_table.hpp"

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "io/input_error.hpp"
#include "io/output_file.hpp"

namespace ofc::io {

std::vector<std::string> sweep_row_fields(const campaign::SweepRow& r, const campaign::SweepOptions& options, bool actuator) {
  std::vector<std::string> f{std::to_string(r.index)};
  for (const auto& v : r.values)
    f.push_back(!v.set ? "" : v.value.text.empty() ? format_double(v.value.value.number) : v.value.text);
  for (const auto& m : simulation::metric_table(actuator))
    f.push_back((m.position_only() && !r.metrics.has_position) || (m.actuator_only() && !r.metrics.has_actuator)
                    ? ""
                    : format_double(m.value(r.metrics)));
  f.push_back(r.status);
  f.push_back(r.rho_max ? format_double(*r.rho_max) : "");
  f.push_back(r.output_feedback ? r.binding : "");
  if (options.check) f.push_back(r.spectral_radius ? format_double(*r.spectral_radius) : "");
  if (options.predict) {
    const auto& p = r.predicted;
    auto field = [&](bool has, double v) { return p && has ? format_double(v) : std::string(); };
    f.push_back(field(true, p ? p->chatter : 0));
    f.push_back(field(p && p->has_position, p ? p->rms_pos : 0));
    f.push_back(field(p && p->has_attitude, p ? p->rms_att : 0));
    f.push_back(field(p && p->has_observer, p ? p->rms_est : 0));
  }
  return f;
}

namespace fs = std::filesystem;

std::string SweepFileHeader::identity_line() const {
  std::string s =
      "# ofc " + version + " sweep " + fingerprint + " runs " + std::to_string(runs) + " per_point " + std::to_string(per_point);
  if (shards > 0) s += " shard " + std::to_string(shard) + "/" + std::to_string(shards);
  return s + "\n";
}

std::string SweepFileHeader::first_line() const {
  std::string s = identity_line();
  if (!revision.empty()) s.insert(s.size() - 1, " git " + revision);
  return s;
}

std::string SweepFileHeader::header_row() const { return csv_line(columns); }

std::string csv_line(const std::vector<std::string>& fields) {
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) out += ',';
    const std::string& f = fields[i];
    if (f.find_first_of(",\"\n\r") == std::string::npos) {
      out += f;
      continue;
    }
    out += '"';
    for (char c : f) {
      if (c == '"') out += '"';
      out += c;
    }
    out += '"';
  }
  return out + "\n";
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') out.back() += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        out.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

long shard_run_count(long runs, int shard, int shards) {
  if (shards <= 0) return runs;
  const long k = shard - 1;
  return runs > k ? (runs - k + shards - 1) / shards : 0;
}

long shard_run_index(long k, int shard, int shards) { return shards <= 0 ? k : k * shards + (shard - 1); }

namespace {

/// Reads whole lines; `complete` is false for a last line without '\n' (cut by a kill).
struct LineReader {
  std::ifstream in;
  explicit LineReader(const std::string& path) : in(path, std::ios::binary) {}
  bool next(std::string& line, bool& complete) {
    line.clear();
    if (!std::getline(in, line)) return false;
    complete = !in.eof();
    return true;
  }
};

long parse_index(const std::string& line) {
  const std::size_t comma = line.find(',');
  const std::string f = line.substr(0, comma);
  if (f.empty() || f.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stol(f);
}

SweepFileHeader parse_first_line(const std::string& path, const std::string& line) {
  SweepFileHeader h;
  std::istringstream is(line);
  std::string hash, ofc, sweep, runs_word, per_word;
  is >> hash >> ofc >> h.version >> sweep >> h.fingerprint >> runs_word >> h.runs >> per_word >> h.per_point;
  if (hash != "#" || ofc != "ofc" || sweep != "sweep" || runs_word != "runs" || per_word != "per_point" || !is)
    throw InputError(path, "line 1",
                     "expected `# ofc VERSION sweep FINGERPRINT runs M per_point S [shard K/N]` (not an ofc sweep file)");
  std::string word, value;
  if (is >> word >> value && word == "shard") {
    const std::size_t slash = value.find('/');
    if (slash == std::string::npos) throw InputError(path, "line 1", "expected ` shard K/N` after the run count");
    const std::string k = value.substr(0, slash), n = value.substr(slash + 1);
    auto small_number = [](const std::string& t) {
      return !t.empty() && t.size() <= 9 && t.find_first_not_of("0123456789") == std::string::npos;
    };
    if (!small_number(k) || !small_number(n))
      throw InputError(path, "line 1", "expected ` shard K/N` with K and N whole numbers, got `" + value + "`");
    h.shard = std::stoi(k);
    h.shards = std::stoi(n);
    if (!(is >> word >> value)) return h;
  }
  if (!word.empty()) {
    if (word != "git" || value.empty())
      throw InputError(path, "line 1", "expected ` shard K/N` or ` git REVISION` after the run count");
    h.revision = value;
  }
  return h;
}

}  // namespace

SweepJournal::SweepJournal(const std::string& final_path, const SweepFileHeader& header, bool resume)
    : final_(final_path), partial_(final_path + ".partial") {
  prepare_output(final_path);  // checks the target and creates its folder; the journal is `partial_`
  std::error_code ec;
  const std::string want1 = header.first_line(), want2 = header.header_row();
  std::uintmax_t keep_bytes = 0;
  if (resume && fs::exists(partial_)) {
    LineReader r(partial_);
    std::string line;
    bool complete = false;
    std::string first;
    bool same = r.next(first, complete) && complete;
    try {
      same = same && parse_first_line(partial_, first).identity_line() == header.identity_line();
    } catch (const InputError&) {
      same = false;
    }
    if (same && r.next(line, complete) && complete && line + "\n" == want2) {
      keep_bytes = first.size() + 1 + want2.size();
      for (;;) {
        if (!r.next(line, complete) || !complete) break;
        if (parse_index(line) != shard_run_index(kept_, header.shard, header.shards)) break;
        keep_bytes += line.size() + 1;
        ++kept_;
      }
    } else {
      throw InputError(partial_, "line 1",
                       "a partial file of another sweep (or of another shard, or corrupt): remove it or run without --resume");
    }
  }
  if (keep_bytes > 0) {
    fs::resize_file(partial_, keep_bytes, ec);  // drop a cut last line
    if (ec) throw OutputError(partial_ + ": cannot truncate (" + ec.message() + ")");
    f_ = std::fopen(partial_.c_str(), "ab");
  } else {
    f_ = std::fopen(partial_.c_str(), "wb");
    if (f_) {
      std::fputs(want1.c_str(), f_);
      std::fputs(want2.c_str(), f_);
      std::fflush(f_);
    }
  }
  if (!f_) throw OutputError(partial_ + ": cannot write");
}

SweepJournal::~SweepJournal() {
  if (f_) std::fclose(f_);
}

void SweepJournal::append(const std::string& line) {
  if (std::fputs(line.c_str(), f_) < 0 || std::fflush(f_) != 0) throw OutputError(partial_ + ": write failed");
}

void SweepJournal::commit() {
  if (std::fflush(f_) != 0 || ::fsync(fileno(f_)) != 0) throw OutputError(partial_ + ": write failed");
  std::fclose(f_);
  f_ = nullptr;
  std::error_code ec;
  fs::rename(partial_, final_, ec);  // not rename_into_place: a partial file that cannot be renamed stays resumable
  if (ec) throw OutputError(final_ + ": cannot rename into place (" + ec.message() + ")");
}

SweepFileHeader read_sweep_file(const std::string& path,
                                const std::function<void(const std::vector<std::string>&, const std::string&)>& row) {
  LineReader r(path);
  if (!r.in) throw InputError(path, "", "cannot open the file");
  std::string line;
  bool complete = false;
  if (!r.next(line, complete) || !complete) throw InputError(path, "line 1", "expected an ofc sweep file, found it empty or cut");
  SweepFileHeader h = parse_first_line(path, line);
  if (!r.next(line, complete) || !complete || line.rfind("index,", 0) != 0)
    throw InputError(path, "line 2", "expected the header row `index,...`");
  h.columns = split_csv_line(line);
  long n = 2;
  while (r.next(line, complete)) {
    ++n;
    if (!complete)
      throw InputError(path, "line " + std::to_string(n), "a cut last line (an interrupted write): not a complete sweep file");
    const std::vector<std::string> f = split_csv_line(line);
    if (f.size() != h.columns.size() || parse_index(line) < 0)
      throw InputError(path, "line " + std::to_string(n),
                       "expected " + std::to_string(h.columns.size()) + " fields starting with the run index");
    row(f, line);
  }
  return h;
}

bool sweep_file_complete(const std::string& path, const SweepFileHeader& header) {
  if (!fs::exists(path)) return false;
  try {
    long rows = 0;
    const SweepFileHeader h = read_sweep_file(path, [&](const std::vector<std::string>&, const std::string&) { ++rows; });
    return h.identity_line() == header.identity_line() && h.header_row() == header.header_row() &&
           rows == shard_run_count(header.runs, header.shard, header.shards);
  } catch (const InputError&) {
    return false;
  }
}

SweepFileHeader merge_sweep_shards(const std::vector<std::string>& shards, const std::string& out) {
  // Constant memory: the shards are read three times (headers, then each shard's slice and
  // order, then a k-way merge), and no row is held beyond the one being copied.
  if (shards.empty()) throw InputError("command line", "SHARD.csv", "expected at least one shard file");
  SweepFileHeader first;
  std::map<int, std::string> seen;
  for (const std::string& path : shards) {
    const SweepFileHeader h = read_sweep_file(path, [](const std::vector<std::string>&, const std::string&) {});
    if (h.shards == 0)
      throw InputError(path, "line 1", "expected a shard file (`shard K/N` in its first line), got a whole sweep");
    if (seen.empty()) first = h;
    if (h.fingerprint != first.fingerprint || h.runs != first.runs)
      throw InputError(path, "line 1",
                       "a shard of another sweep (fingerprint " + h.fingerprint + ", " + std::to_string(h.runs) + " runs) than " +
                           seen.begin()->second + " (fingerprint " + first.fingerprint + ", " + std::to_string(first.runs) +
                           " runs)");
    if (h.shards != first.shards)
      throw InputError(path, "line 1",
                       "a shard of " + std::to_string(h.shards) + " where " + seen.begin()->second + " is one of " +
                           std::to_string(first.shards));
    if (h.columns != first.columns) throw InputError(path, "line 2", "other columns than " + seen.begin()->second);
    if (!seen.emplace(h.shard, path).second)
      throw InputError(
          path, "line 1",
          "shard " + std::to_string(h.shard) + "/" + std::to_string(h.shards) + " given twice (also " + seen[h.shard] + ")");
  }
  for (int k = 1; k <= first.shards; ++k)
    if (!seen.count(k))
      throw InputError(shards.front(), "line 1",
                       "shard " + std::to_string(k) + "/" + std::to_string(first.shards) + " is missing");
  // Every index exactly once, each from the shard that owns it, in the order a shard is written
  // (its c-th row is run c N + K - 1): then the merge below needs one row of each shard at a time.
  for (const auto& [k, path] : seen) {
    long count = 0;
    std::string disorder;  // the first row out of place; reported after the count, which says more
    read_sweep_file(path, [&, k = k, path = path](const std::vector<std::string>& f, const std::string&) {
      const long idx = std::stol(f[0]);
      if (idx % first.shards != k - 1)
        throw InputError(path, "index " + f[0],
                         "a run of another shard (shard " + std::to_string(k) + "/" + std::to_string(first.shards) + ")");
      if (disorder.empty() && idx != shard_run_index(count, k, first.shards))
        disorder = "index " + f[0] + ": expected run " + std::to_string(shard_run_index(count, k, first.shards)) + " here";
      ++count;
    });
    if (count != shard_run_count(first.runs, k, first.shards))
      throw InputError(path, "",
                       "holds " + std::to_string(count) + " of its " +
                           std::to_string(shard_run_count(first.runs, k, first.shards)) +
                           " runs: an unfinished shard (resume it with --resume)");
    if (!disorder.empty())
      throw InputError(
          path, disorder.substr(0, disorder.find(':')),
          disorder.substr(disorder.find(':') + 2) + ": rows out of run order or given twice (not a shard as ofc writes it)");
  }
  SweepFileHeader whole = first;
  whole.shard = whole.shards = 0;
  std::vector<std::unique_ptr<LineReader>> readers;  // readers[k - 1]: shard k, past its two header lines
  std::string line;
  bool complete = false;
  for (const auto& [k, path] : seen) {
    readers.push_back(std::make_unique<LineReader>(path));
    for (int j = 0; j < 2; ++j)
      if (!readers.back()->next(line, complete)) throw InputError(path, "", "changed while being merged");
  }
  write_atomically(out, [&](std::ostream& o) {
    o << whole.first_line() << whole.header_row();
    for (long i = 0; i < whole.runs; ++i) {
      LineReader& r = *readers[static_cast<std::size_t>(i % first.shards)];
      if (!r.next(line, complete) || !complete || parse_index(line) != i)
        throw InputError(seen[static_cast<int>(i % first.shards) + 1], "index " + std::to_string(i),
                         "changed while being merged");
      o << line << '\n';
    }
  });
  return whole;
}

}  // namespace ofc::io
