#include "world/step_log.h"

#include "base/overloaded.h"

namespace improv::world {

std::uint32_t StepLog::copy_text(std::string_view text) {
  const auto at = static_cast<std::uint32_t>(text_.size());
  text_.append(text);
  return at;
}

void StepLog::event(const mind::Event& event) {
  Logged logged{event};
  using E = mind::Event;
  std::visit(Overloaded{
                 [&](const E::Choice& c) {
                   logged.refs = static_cast<std::uint32_t>(refs_.size());
                   logged.numbers = static_cast<std::uint32_t>(numbers_.size());
                   refs_.insert(refs_.end(), c.candidates.begin(), c.candidates.end());
                   numbers_.insert(numbers_.end(), c.weights.begin(), c.weights.end());
                 },
                 [&](const E::Cue& c) {
                   logged.refs = static_cast<std::uint32_t>(refs_.size());
                   refs_.insert(refs_.end(), c.recipients.begin(), c.recipients.end());
                 },
                 [&](const E::Say& c) { logged.text = copy_text(c.text); },
                 [&](const E::Warning& c) { logged.text = copy_text(c.text); },
                 [&](const E::WidgetShow& c) { logged.text = copy_text(c.label); },
                 [&](const E::WidgetHide& c) { logged.text = copy_text(c.label); },
                 // The others hold no span or text (a scene.reload is emitted only by a
                 // take-over, on the stage's thread, and never logged).
                 [](const auto&) {},
             },
             event.what);
  add(Kind::event, events_, logged);
}

const mind::Event& StepLog::restored(Logged& logged) {
  using E = mind::Event;
  auto text = [&](std::string_view was) {
    return std::string_view(text_.data() + logged.text, was.size());
  };
  std::visit(Overloaded{
                 [&](E::Choice& c) {
                   c.candidates = {refs_.data() + logged.refs, c.candidates.size()};
                   c.weights = {numbers_.data() + logged.numbers, c.weights.size()};
                 },
                 [&](E::Cue& c) {
                   c.recipients = {refs_.data() + logged.refs, c.recipients.size()};
                 },
                 [&](E::Say& c) { c.text = text(c.text); },
                 [&](E::Warning& c) { c.text = text(c.text); },
                 [&](E::WidgetShow& c) { c.label = text(c.label); },
                 [&](E::WidgetHide& c) { c.label = text(c.label); },
                 [](auto&) {},
             },
             logged.event.what);
  return logged.event;
}

void StepLog::change(const Change& change) { add(Kind::change, changes_, change); }

void StepLog::ask(SpeechRequest request, SourcePos where) {
  order_.push_back(Kind::ask);
  if (say_count_ == says_.size()) says_.emplace_back();
  Say& say = says_[say_count_++];
  say.request = std::move(request);
  say.where = where;
}

const Value* StepLog::pending(const PropertyKey& key, Id actor) const {
  for (auto c = changes_.rbegin(); c != changes_.rend(); ++c) {
    const auto* property = std::get_if<PropertyChange>(&*c);
    if (property && property->by == actor && property->key == key) return &property->value;
  }
  return nullptr;
}

bool StepLog::asked_to_take(Id actor, Id prop) const {
  for (const TakeRequest& r : takes_) {
    if (r.actor == actor && r.prop == prop) return true;
  }
  return false;
}

bool StepLog::dropped(Id prop) const {
  for (Id p : drops_) {
    if (p == prop) return true;
  }
  return false;
}

namespace {
// Twice what is needed when it grows: a total a little above the last one does not grow it again.
template <typename Buffer>
void room(Buffer& buffer, std::size_t size) {
  if (buffer.capacity() < size) buffer.reserve(2 * size);
}
}  // namespace

void StepLog::make_room(std::span<StepLog> logs) {
  std::size_t order = 0, events = 0, changes = 0, takes = 0, drops = 0, says = 0, divisions = 0,
              cues = 0, refs = 0, numbers = 0, text = 0;
  for (const StepLog& log : logs) {
    order += log.order_.size();
    events += log.events_.size();
    changes += log.changes_.size();
    takes += log.takes_.size();
    drops += log.drops_.size();
    says += log.say_count_;
    divisions += log.divisions_.size();
    cues += log.cues_.size();
    refs += log.refs_.size();
    numbers += log.numbers_.size();
    text += log.text_.size();
  }
  for (StepLog& log : logs) {
    room(log.order_, order);
    room(log.events_, events);
    room(log.changes_, changes);
    room(log.takes_, takes);
    room(log.drops_, drops);
    room(log.says_, says);
    room(log.divisions_, divisions);
    room(log.cues_, cues);
    room(log.refs_, refs);
    room(log.numbers_, numbers);
    room(log.text_, text);
  }
}

StepLog::Mark StepLog::mark() const {
  Mark m;
  m.entries = static_cast<std::uint32_t>(order_.size());
  const std::size_t sizes[7] = {events_.size(), changes_.size(),   takes_.size(), drops_.size(),
                                say_count_,     divisions_.size(), cues_.size()};
  for (int k = 0; k < 7; ++k) m.items[k] = static_cast<std::uint32_t>(sizes[k]);
  return m;
}

void StepLog::clear() {
  order_.clear();
  events_.clear();
  changes_.clear();
  takes_.clear();
  drops_.clear();
  say_count_ = 0;
  divisions_.clear();
  cues_.clear();
  refs_.clear();
  numbers_.clear();
  text_.clear();
}

}  // namespace improv::world
