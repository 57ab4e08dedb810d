#include "src/sim/run_log.h"

namespace tacsim {

void RunLog::Write() {
  if (sinks_.empty()) return;
  if (!header_written_) {
    for (auto* s : sinks_) s->Header(columns_);
    header_written_ = true;
  }
  row_.clear();
  row_texts_.clear();
  for (const auto& get : numbers_) row_.push_back(get());
  for (const auto& get : texts_) row_texts_.push_back(get());
  for (auto* s : sinks_) s->Row(row_, row_texts_);
}

}  // namespace tacsim
