/* meltable: one parser for the `keyword value` pairs of the package's styles
 * (pair_style gran model meltable, fix melt/layer, fix wall/shear/spring),
 * with one error style: "<style>: <what>" naming the keyword and what is
 * allowed. */
#ifndef MELTABLE_ARGS_H
#define MELTABLE_ARGS_H

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "error.h"

namespace meltable {

class KeywordArgs {
 public:
  /* arg[first..narg) as keyword value pairs; allowed: the keywords, as the
   * error for an unknown one lists them */
  KeywordArgs(LAMMPS_NS::Error *error, const char *style, int narg, char **arg, int first,
              const std::string &allowed)
    : error_(error), style_(style), narg_(narg), arg_(arg), iarg_(first), allowed_(allowed)
  {
  }

  bool more() const { return iarg_ < narg_; }
  void next() { iarg_ += 2; }
  std::string key() const { return arg_[iarg_]; }

  void fail(const std::string &what) const
  {
    const std::string msg = std::string(style_) + ": " + what;
    error_->all(FLERR, msg.c_str());
  }
  void unknown() const { fail("unknown keyword '" + key() + "' (allowed: " + allowed_ + ")"); }

  /* the value of the current keyword; `needs` names what is missing */
  std::string value(const char *needs = "a value") const
  {
    if (iarg_ + 1 >= narg_) fail("keyword '" + key() + "' needs " + needs);
    return arg_[iarg_ + 1];
  }
  double number() const
  {
    const std::string v = value();
    char *end = NULL;
    const double x = strtod(v.c_str(), &end);
    if (end == v.c_str() || *end != '\0' || !std::isfinite(x)) fail(key() + " '" + v + "' is not a number");
    return x;
  }
  /* one of the words; returns its index */
  int choice(const std::vector<std::string> &words) const
  {
    const std::string v = value();
    std::string list;
    for (size_t k = 0; k < words.size(); k++) {
      if (v == words[k]) return static_cast<int>(k);
      list += (k ? ", " : "") + words[k];
    }
    fail(key() + " '" + v + "' (allowed: " + list + ")");
    return -1;
  }
  /* a switch: yes_word -> true, no_word -> false */
  bool flag(const char *yes_word = "on", const char *no_word = "off") const
  {
    return choice({yes_word, no_word}) == 0;
  }

 private:
  LAMMPS_NS::Error *error_;
  const char *style_;
  int narg_;
  char **arg_;
  int iarg_;
  std::string allowed_;
};

}  // namespace meltable

#endif
