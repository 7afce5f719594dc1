#include "methods/fusion_model.hpp"

#include <Eigen/Core>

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

void evaluate(const Model &model, const float *features, int count, double *weights) {
    using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    Matrix units(count, model.inputs);
    for (int f = 0; f < count; ++f)
        for (int i = 0; i < model.inputs; ++i)
            units(f, i) = (static_cast<double>(features[f * model.inputs + i]) - model.mean[i]) *
                          model.scale[i];
    for (int l = 0; l < model.layer_count; ++l) {
        const Layer &layer = model.layers[l];
        const Eigen::Map<const Matrix> w(layer.weights, layer.outputs, layer.inputs);
        const Eigen::Map<const Eigen::RowVectorXd> bias(layer.bias, layer.outputs);
        Matrix next = units * w.transpose();
        next.rowwise() += bias;
        if (l + 1 < model.layer_count) next = next.cwiseMax(0.0);
        units.swap(next);
    }
    for (int f = 0; f < count; ++f)
        softmax(units.row(f).data(), model.outputs, weights + f * model.outputs);
}

} // namespace mdn::fusion_model
