#include "methods/fusion_model.hpp"

#include "kernels/kernels.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mdn::fusion_model {

void softmax(const double *logits, int count, double *weights) {
    const double top = *std::max_element(logits, logits + count);
    double total = 0.0;
    for (int k = 0; k < count; ++k)
        total += weights[k] = std::exp(logits[k] - top);
    for (int k = 0; k < count; ++k)
        weights[k] /= total;
}

void evaluate(const Model &model, const float *features, int count, double *weights) {
    const kernels::Kernels &kernel = kernels::kernels();
    int widest = model.inputs;
    for (int l = 0; l < model.layer_count; ++l)
        widest = std::max(widest, model.layers[l].outputs);
    // A row of the block's faces per unit (the kernel's vector lanes are faces), padded.
    const int stride =
        (count + kernels::kDenseLanes - 1) / kernels::kDenseLanes * kernels::kDenseLanes;
    std::vector<double> units(static_cast<std::size_t>(widest) * stride, 0.0), next(units.size());
    for (int f = 0; f < count; ++f)
        for (int i = 0; i < model.inputs; ++i)
            units[static_cast<std::size_t>(i) * stride + f] =
                (static_cast<double>(features[f * model.inputs + i]) - model.mean[i]) *
                model.scale[i];
    for (int l = 0; l < model.layer_count; ++l) {
        const Layer &layer = model.layers[l];
        kernel.dense_layer(layer.weights, layer.bias, layer.inputs, layer.outputs, stride,
                           units.data(), l + 1 < model.layer_count, next.data());
        units.swap(next);
    }
    std::vector<double> logits(static_cast<std::size_t>(model.outputs));
    for (int f = 0; f < count; ++f) {
        for (int k = 0; k < model.outputs; ++k)
            logits[k] = units[static_cast<std::size_t>(k) * stride + f];
        softmax(logits.data(), model.outputs, weights + f * model.outputs);
    }
}

} // namespace mdn::fusion_model
