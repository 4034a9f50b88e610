#include "plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "base/read_file.h"
#include "io/motion_files.h"
#include "lang/aliasing.h"
#include "lang/loader.h"
#include "report.h"
#include "speech.h"
#include "world/directives.h"
#include "world/stage.h"

namespace improv::apps {
namespace {

constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                    "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};

struct Series {
  std::string label;
  std::vector<double> values;
};

// One panel: a box with a y range, ticks and polylines.
void panel(std::string& svg, const std::vector<Series>& series, double x0, double y0, double width,
           double height, double seconds, const char* unit, std::size_t colour_base) {
  double low = 0, high = 1;
  bool first = true;
  for (const Series& s : series) {
    for (double v : s.values) {
      if (first) low = high = v, first = false;
      low = std::min(low, v);
      high = std::max(high, v);
    }
  }
  if (high - low < 1e-9) high = low + 1;
  double margin = (high - low) * 0.05;
  low -= margin;
  high += margin;
  svg += fmt::format("<rect x='{}' y='{}' width='{}' height='{}' fill='white' stroke='#999'/>\n",
                     x0, y0, width, height);
  for (int i = 0; i <= 4; ++i) {
    double v = low + (high - low) * i / 4;
    double y = y0 + height - height * i / 4;
    svg += fmt::format("<line x1='{}' x2='{}' y1='{:.1f}' y2='{:.1f}' stroke='#eee'/>\n", x0,
                       x0 + width, y, y);
    svg += fmt::format("<text x='{}' y='{:.1f}' font-size='11' text-anchor='end'>{:.3g}</text>\n",
                       x0 - 4, y + 4, v);
  }
  for (int s = 0; s <= static_cast<int>(seconds);
       s += std::max(1, static_cast<int>(seconds / 10))) {
    double x = x0 + width * s / seconds;
    svg += fmt::format("<text x='{:.1f}' y='{}' font-size='11' text-anchor='middle'>{}s</text>\n",
                       x, y0 + height + 14, s);
  }
  svg += fmt::format("<text x='{}' y='{}' font-size='12' fill='#555'>{}</text>\n", x0 + 4, y0 + 14,
                     unit);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    const char* colour = kColours[(colour_base + k) % std::size(kColours)];
    std::string points;
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      double x = x0 + width * i / std::max<std::size_t>(1, s.values.size() - 1);
      double y = y0 + height - height * (s.values[i] - low) / (high - low);
      points += fmt::format("{:.1f},{:.1f} ", x, y);
    }
    svg += fmt::format("<polyline fill='none' stroke='{}' stroke-width='1.5' points='{}'/>\n",
                       colour, points);
    svg += fmt::format("<text x='{}' y='{}' font-size='12' fill='{}'>{}</text>\n", x0 + width + 10,
                       y0 + 16 + 16 * k, colour, s.label);
  }
}

}  // namespace

int plot(const PlotOptions& options) {
  SourceSet sources;
  Diagnostics diagnostics;
  improv::io::MotionFiles motion(sources);
  auto scene = lang::load_scene(options.files, sources, diagnostics, nullptr, &motion);
  if (scene) lang::warn_signals_faster_than_steps(*scene, options.rate, diagnostics);
  std::vector<world::Directive> directives;
  if (scene && !options.directives.empty()) {
    if (auto text = read_file(options.directives, {}, diagnostics)) {
      if (auto d = world::parse_directives(options.directives, std::move(*text), *scene, sources,
                                           diagnostics))
        directives = *d;
    }
  }
  if (report(diagnostics, sources, options.max_errors) || !scene) return 1;
  auto speech = open_speech();
  world::Stage stage(*scene, {options.rate, options.seed, true});
  stage.speak_with(speech.get());
  for (auto& d : directives) stage.direct(d);
  // Which actor.
  lang::Id actor = lang::kNoId;
  for (lang::Id a = 0; a < scene->actors.size(); ++a) {
    bool named = options.actor.empty() || scene->names.text(scene->actors[a].name) == options.actor;
    if (named && stage.body(a)) {
      actor = a;
      break;
    }
  }
  if (actor == lang::kNoId) {
    fmt::print(stderr, "error: {}\n",
               options.actor.empty() ? "no actor of the scene has a body"
                                     : fmt::format("no actor \"{}\" with a body", options.actor));
    return 1;
  }
  const anim::Body& body = *stage.body(actor);
  // Which DOFs and which groups' weights.
  std::vector<std::size_t> dof_index;
  for (const std::string& name : options.dofs) {
    std::size_t found = body.dof_count();
    for (std::size_t i = 0; i < body.dof_count(); ++i) {
      if (body.dof_name(i) == name) found = i;
    }
    if (found == body.dof_count()) {
      fmt::print(stderr,
                 "error: the model has no DOF \"{}\" (DOFs are named like R_UP_ARM.pitch, "
                 "R_HAND.x, SMILE)\n",
                 name);
      return 1;
    }
    dof_index.push_back(found);
  }
  std::vector<lang::Id> weight_actions;
  for (lang::Id g : scene->actors[actor].groups) {
    const lang::Group& group = scene->groups[g];
    if (group.kind != lang::GroupKind::actions) continue;
    bool wanted = options.groups.empty()
                      ? false
                      : std::find(options.groups.begin(), options.groups.end(),
                                  scene->names.text(group.name)) != options.groups.end();
    if (wanted)
      weight_actions.insert(weight_actions.end(), group.members.begin(), group.members.end());
  }
  std::vector<Series> dofs(dof_index.size()), weights(weight_actions.size());
  for (std::size_t i = 0; i < dof_index.size(); ++i) dofs[i].label = options.dofs[i];
  for (std::size_t i = 0; i < weight_actions.size(); ++i) {
    weights[i].label = scene->names.text(scene->actions[weight_actions[i]].name);
  }
  auto sample = [&] {
    for (std::size_t i = 0; i < dof_index.size(); ++i)
      dofs[i].values.push_back(body.dof(dof_index[i]));
    for (std::size_t i = 0; i < weight_actions.size(); ++i)
      weights[i].values.push_back(body.weight(weight_actions[i]));
  };
  stage.start();
  sample();
  for (long i = 0, n = std::lround(options.seconds * stage.rate()); i < n; ++i) {
    stage.step();
    sample();
  }
  double width = 900, height = 260, x0 = 60, y0 = 30;
  int panels = (dofs.empty() ? 0 : 1) + (weights.empty() ? 0 : 1);
  if (panels == 0) {
    fmt::print(stderr, "error: name at least one --dof or --group to plot\n");
    return 1;
  }
  std::string svg = fmt::format(
      "<svg xmlns='http://www.w3.org/2000/svg' width='{}' height='{}' font-family='sans-serif'>\n"
      "<text x='{}' y='18' font-size='14'>{} — {}</text>\n",
      x0 + width + 200, y0 + panels * (height + 40), x0,
      scene->names.text(scene->actors[actor].name), options.files.front());
  double y = y0;
  if (!dofs.empty()) {
    panel(svg, dofs, x0, y, width, height, options.seconds, "DOFs (degrees, metres, weights)", 0);
    y += height + 40;
  }
  if (!weights.empty())
    panel(svg, weights, x0, y, width, height, options.seconds, "group weights", dofs.size());
  svg += "</svg>\n";
  std::FILE* out = std::fopen(options.out.c_str(), "wb");
  bool written = out && std::fwrite(svg.data(), 1, svg.size(), out) == svg.size();
  written = written && std::fflush(out) == 0;
  if (out && std::fclose(out) != 0) written = false;
  if (!written) {
    fmt::print(stderr, "error: cannot write {}: {}\n", options.out, std::strerror(errno));
    return 1;
  }
  fmt::print("wrote {}\n", options.out);
  return 0;
}

}  // namespace improv::apps
