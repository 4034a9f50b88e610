#pragma once
// What one of the stage's threads did in one phase of a step, held in the order done so that the
// stage can replay it, on its own thread and in cast order, as though those actors had stepped
// one after another (docs/ARCHITECTURE.md, "Threads"): the events for observers, the changes for
// the blackboard, the takes, drops and says, the divisions by zero. A thread steps several
// pieces of the cast into its log, one after another; each piece's entries begin at a mark().
//
// Events are copied whole: their spans and texts are valid only while they are emitted, so the
// log keeps its own copies and hands replay events whose spans point into them. Every buffer
// keeps its capacity when cleared, so a log in steady use allocates nothing. (One log a thread
// rather than one a piece: a thread's share of a phase varies less from step to step than a
// piece's, so its buffers reach their size sooner.)

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "mind/environment.h"
#include "world/arbiter.h"
#include "world/blackboard.h"
#include "world/speaker.h"

namespace improv::world {

class StepLog {
 public:
  // The entries, as replay() hands them back.
  struct Emitted {
    const mind::Event& event;  // its spans and texts valid until clear()
  };
  struct Written {
    const Change& change;
  };
  struct Took {
    TakeRequest request;
  };
  struct Dropped {
    Id prop = kNoId;
  };
  struct Asked {
    SpeechRequest& request;  // the stage's to move
    SourcePos where;         // the say's
  };
  struct DividedByZero {
    Id actor = kNoId;
    SourcePos where;
  };
  // A cue: never from an actor whose step runs on a thread (those that can cue step on the
  // stage's own), kept so that even a mistake there gives the same trace on every run.
  struct Cued {
    Id actor = kNoId;
    lang::ObjectRef what, it;
    Id by = kNoId;
  };

  void event(const mind::Event& event);
  void change(const Change& change);
  void take(TakeRequest request) { add(Kind::take, takes_, request); }
  void drop(Id prop) { add(Kind::drop, drops_, prop); }
  void ask(SpeechRequest request, SourcePos where);
  void divided_by_zero(Id actor, SourcePos where) {
    add(Kind::divided_by_zero, divisions_, DividedByZero{actor, where});
  }
  void cue(const Cued& cue) { add(Kind::cue, cues_, cue); }

  // The latest value `actor` wrote for `key` in this log, or nullptr.
  const Value* pending(const PropertyKey& key, Id actor) const;
  // Whether `actor` asked to take `prop` in this log.
  bool asked_to_take(Id actor, Id prop) const;
  // Whether someone dropped `prop` in this log.
  bool dropped(Id prop) const;
  bool empty() const { return order_.empty(); }

  // Where the entries recorded from now on begin.
  struct Mark {
    std::uint32_t entries = 0;
    std::uint32_t items[7] = {0, 0, 0, 0, 0, 0, 0};  // in each kind's buffer
  };
  Mark mark() const;
  // Calls f with every entry from `from` on, up to `to` entries in all (the log's end by
  // default), in the order recorded: an Emitted, a Written, a Took, ...
  template <typename F>
  void replay(F&& f, const Mark& from, std::uint32_t to);
  // Every entry (no default arguments above: clang cannot take a nested struct's default
  // member initializers there).
  template <typename F>
  void replay(F&& f) {
    replay(std::forward<F>(f), Mark{}, ~std::uint32_t{0});
  }
  // Forgets every entry; keeps every buffer's capacity.
  void clear();
  // Room in each of `logs` for what they hold together, before they are cleared: however the
  // next phase's pieces fall to the threads, one log can take them all without growing, as long
  // as the phase does no more than the biggest so far.
  static void make_room(std::span<StepLog> logs);

 private:
  enum class Kind : std::uint8_t { event, change, take, drop, ask, divided_by_zero, cue };
  struct Logged {
    mind::Event event;
    // Where the copies of its spans and texts begin: in refs_, numbers_ and text_.
    std::uint32_t refs = 0, numbers = 0, text = 0;
  };
  template <typename T>
  void add(Kind kind, std::vector<T>& to, T item) {
    order_.push_back(kind);
    to.push_back(std::move(item));
  }
  // The event with its spans and texts pointed at this log's copies.
  const mind::Event& restored(Logged& logged);
  std::uint32_t copy_text(std::string_view text);

  std::vector<Kind> order_;  // every entry's kind, in order; each kind's items in its vector
  std::vector<Logged> events_;
  std::vector<Change> changes_;
  std::vector<TakeRequest> takes_;
  std::vector<Id> drops_;
  struct Say {
    SpeechRequest request;
    SourcePos where;
  };
  std::vector<Say> says_;
  std::size_t say_count_ = 0;  // says_ in use (the rest keep their strings' capacity)
  std::vector<DividedByZero> divisions_;
  std::vector<Cued> cues_;
  std::vector<lang::ObjectRef> refs_;
  std::vector<double> numbers_;
  std::string text_;
};

template <typename F>
void StepLog::replay(F&& f, const Mark& from, std::uint32_t to) {
  Mark next = from;
  const std::size_t end = std::min<std::size_t>(to, order_.size());
  for (std::size_t entry = from.entries; entry < end; ++entry) {
    const Kind kind = order_[entry];
    std::uint32_t& i = next.items[static_cast<std::size_t>(kind)];
    switch (kind) {
      case Kind::event:
        f(Emitted{restored(events_[i++])});
        break;
      case Kind::change:
        f(Written{changes_[i++]});
        break;
      case Kind::take:
        f(Took{takes_[i++]});
        break;
      case Kind::drop:
        f(Dropped{drops_[i++]});
        break;
      case Kind::ask: {
        Say& say = says_[i++];
        f(Asked{say.request, say.where});
        break;
      }
      case Kind::divided_by_zero:
        f(divisions_[i++]);
        break;
      case Kind::cue:
        f(cues_[i++]);
        break;
    }
  }
}

}  // namespace improv::world
