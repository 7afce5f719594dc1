#include "methods/fusion_model.hpp"

#include <algorithm>
#include <cmath>

namespace mdn::fusion_model {

void softmax(const double *logits, int count, double *weights) {
    const double top = *std::max_element(logits, logits + count);
    double total = 0.0;
    for (int k = 0; k < count; ++k)
        total += weights[k] = std::exp(logits[k] - top);
    for (int k = 0; k < count; ++k)
        weights[k] /= total;
}

void evaluate(const Model &model, const float *features, double *weights) {
    double a[kMostUnits], b[kMostUnits];
    for (int i = 0; i < model.inputs; ++i)
        a[i] = (static_cast<double>(features[i]) - model.mean[i]) * model.scale[i];
    double *in = a, *out = b;
    for (int l = 0; l < model.layer_count; ++l) {
        const Layer &layer = model.layers[l];
        for (int o = 0; o < layer.outputs; ++o) {
            const double *row = layer.weights + o * layer.inputs;
            double sum = layer.bias[o];
            for (int i = 0; i < layer.inputs; ++i)
                sum += row[i] * in[i];
            out[o] = l + 1 < model.layer_count ? std::max(sum, 0.0) : sum;
        }
        std::swap(in, out);
    }
    softmax(in, model.outputs, weights);
}

} // namespace mdn::fusion_model
