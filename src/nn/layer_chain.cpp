// LayerChain (layer_chain.hpp): buffer planning and the run over the steps.
#include "layer_chain.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace trav_costmap::nn {

namespace {
bool sameShape(const Shape& a, const Shape& b) {
  return a.channels == b.channels && a.map == b.map && a.batch == b.batch;
}
}  // namespace

void LayerChain::add(std::unique_ptr<Layer> layer, bool keep, int residual_input_of) {
  const int index = next();
  if (residual_input_of != kNoResidual) {
    auto refuse = [&](const std::string& why) {
      throw std::invalid_argument("LayerChain: step " + std::to_string(index) + " (" + layer->name() + "): " + why);
    };
    if (!layer->takesResidual()) refuse("this layer adds no residual");
    if (residual_input_of < 0 || residual_input_of > index) refuse("the residual must be the input of this or an earlier step");
    if (residual_input_of > 0 && residual_input_of < index && !steps_[static_cast<std::size_t>(residual_input_of - 1)].keep)
      refuse("the residual's step " + std::to_string(residual_input_of - 1) + " is not kept");
  }
  Step s;
  s.layer = std::move(layer);
  s.keep = keep;
  s.residual_input_of = residual_input_of;
  steps_.push_back(std::move(s));
  planned_ = {};  // the next plan() sizes the buffers again
}

Shape LayerChain::outShape(const Shape& in, int last) const {
  Shape s = in;
  const std::size_t steps = last < 0 ? steps_.size() : std::min(steps_.size(), static_cast<std::size_t>(last) + 1);
  for (std::size_t i = 0; i < steps; ++i) s = steps_[i].layer->outShape(s);
  return s;
}

double LayerChain::macs(const Shape& in) const {
  Shape s = in;
  double m = 0;
  for (const Step& step : steps_) {
    m += step.layer->macs(s);
    s = step.layer->outShape(s);
  }
  return m;
}

void LayerChain::plan(const Shape& in, int workers) {
  if (sameShape(planned_, in) && planned_workers_ == workers && !buffers_.empty()) return;
  std::vector<std::size_t> sizes(2, 0);
  std::size_t scratch = 0;
  Shape s = in;
  for (std::size_t i = 0; i < steps_.size(); ++i) {
    Step& step = steps_[i];
    step.in = s;
    step.out = step.layer->outShape(s);
    if (step.residual_input_of != kNoResidual &&
        !sameShape(steps_[static_cast<std::size_t>(step.residual_input_of)].in, step.out))
      throw std::invalid_argument("LayerChain: step " + std::to_string(i) + " (" + step.layer->name() +
                                  "): the residual's shape differs from the output's");
    scratch = std::max(scratch, step.layer->scratchFloats(s, workers));
    if (step.keep) {
      step.buffer = sizes.size();
      sizes.push_back(step.out.floats());
    } else {
      // The shared buffer that does not hold this step's input.
      step.buffer = (i > 0 && steps_[i - 1].buffer == 0) ? 1 : 0;
      sizes[step.buffer] = std::max(sizes[step.buffer], step.out.floats());
    }
    s = step.out;
  }
  buffers_.resize(sizes.size());
  for (std::size_t b = 0; b < sizes.size(); ++b) buffers_[b].assign(sizes[b], 0.f);
  scratch_.assign(scratch, 0.f);
  planned_ = in;
  planned_workers_ = workers;
}

const float* LayerChain::inputOf(int step, const float* chain_input) const {
  if (step == 0) return chain_input;
  return buffers_[steps_[static_cast<std::size_t>(step - 1)].buffer].data();
}

const float* LayerChain::run(const float* in, ThreadPool* pool) {
  const float* cur = in;
  for (std::size_t i = 0; i < steps_.size(); ++i) {
    const Step& step = steps_[i];
    LayerContext ctx;
    ctx.scratch = scratch_.data();
    ctx.pool = pool;
    if (step.residual_input_of != kNoResidual) ctx.residual = inputOf(step.residual_input_of, in);
    float* out = buffers_[step.buffer].data();
    step.layer->forward(cur, step.in, out, ctx);
    cur = out;
  }
  return cur;
}

const std::vector<float>& LayerChain::output(int step) const {
  const Step& s = steps_.at(static_cast<std::size_t>(step));
  if (!s.keep) throw std::invalid_argument("LayerChain: step " + std::to_string(step) + " (" + s.layer->name() + ") is not kept");
  static const std::vector<float> kNone;
  return buffers_.empty() ? kNone : buffers_[s.buffer];
}

}  // namespace trav_costmap::nn
