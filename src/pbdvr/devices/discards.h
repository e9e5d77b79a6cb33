#pragma once
// Bookkeeping of the bytes a stream decoder throws away, shared by the CyberGlove and FASTRAK
// decoders so that both count losses the same way.
//
// A run is a stretch of discarded bytes between two accepted frames (records, replies,
// acknowledgements). A piece is a run cut at the record terminators inside it (0x00 for the
// glove, CR LF for the FASTRAK). A record damaged on the line (bytes lost or changed) leaves a
// piece about one record long; stray bytes leave short pieces. So a piece of at least half a
// record counts as round(bytes / record) lost records, and a shorter one as none. The estimate
// is exact as long as stray bursts are shorter than half a record, as on a real line.

#include <cstdint>

namespace pbdvr::devices {

class Discards {
 public:
  // `n` bytes thrown away.
  void Discard(int64_t n) {
    if (n <= 0) return;
    if (!in_run_) ++runs_;
    in_run_ = true;
    bytes_ += n;
    piece_ += n;
  }
  // A record terminator inside the discarded bytes: the piece so far is complete.
  void Cut(int64_t record_bytes) {
    if (piece_ * 2 >= record_bytes && record_bytes > 0) {
      const int64_t k = (piece_ + record_bytes / 2) / record_bytes;
      lost_records_ += k > 0 ? k : 1;
    }
    piece_ = 0;
  }
  // A frame was accepted: the run (and its last piece) ends.
  void Accept(int64_t record_bytes) {
    Cut(record_bytes);
    in_run_ = false;
  }
  void Reset() {
    piece_ = 0;
    in_run_ = false;
  }

  int64_t bytes() const { return bytes_; }
  int64_t runs() const { return runs_; }
  int64_t lost_records() const { return lost_records_; }

 private:
  int64_t bytes_ = 0;
  int64_t runs_ = 0;
  int64_t lost_records_ = 0;
  int64_t piece_ = 0;  // discarded bytes since the last terminator or accepted frame
  bool in_run_ = false;
};

}  // namespace pbdvr::devices
