#include "uraftFieldRefinement.h"
#include "uraftFieldRefiner.h"

#include "uraftRefinementImages.h"
#include "uraftTensorImageBridge.h"

#include <ostream>
#include <sstream>
#include <stdexcept>

namespace uraft
{

FieldRefinement
ParseFieldRefinement(const std::string & name)
{
  for (const auto refinement :
       { FieldRefinement::Automatic, FieldRefinement::DenseInverseSearch, FieldRefinement::None })
  {
    if (name == ToString(refinement))
    {
      return refinement;
    }
  }
  throw std::invalid_argument("unknown refinement '" + name + "' (expected auto, dis or none)");
}

std::string
ToString(FieldRefinement refinement)
{
  switch (refinement)
  {
    case FieldRefinement::None:
      return "none";
    case FieldRefinement::DenseInverseSearch:
      return "dis";
    case FieldRefinement::Automatic:
      return "auto";
  }
  return "unknown";
}

std::ostream &
operator<<(std::ostream & os, FieldRefinement refinement)
{
  return os << ToString(refinement);
}

FieldRefinementParameters
ParseFieldRefinementParameters(const std::string & method, const std::string & disPreset)
{
  FieldRefinementParameters parameters;
  parameters.method = ParseFieldRefinement(method);
  parameters.denseInverseSearch.preset = ParseDenseInverseSearchPreset(disPreset);
  return parameters;
}

torch::Tensor
RefineFlow(const ImageType * fixed, const ImageType * moving, const torch::Tensor & flow,
           const FieldRefinementParameters & parameters)
{
  switch (parameters.method)
  {
    case FieldRefinement::DenseInverseSearch:
    case FieldRefinement::Automatic:
      return RefineFlow(fixed, moving, flow, parameters.denseInverseSearch);
    case FieldRefinement::None:
      break;
  }
  RequireOneSize(fixed, moving, flow, "refinement");
  return WritableFlowCopy(flow);
}

DisplacementFieldType::Pointer
RefineDisplacementField(const ImageType * fixed, const ImageType * moving, const DisplacementFieldType * field,
                        const FieldRefinementParameters & parameters)
{
  return FlowToDisplacementField(RefineFlow(fixed, moving, DisplacementFieldToFlow(field), parameters), field);
}

std::string
Describe(const FieldRefinementParameters & parameters)
{
  std::ostringstream text;
  text << parameters.method;
  if (parameters.method == FieldRefinement::Automatic)
  {
    text << ": the model's fine update, or dis";
  }
  if (parameters.method != FieldRefinement::None)
  {
    const auto & search = parameters.denseInverseSearch;
    text << " (preset " << DenseInverseSearchPresetName(search.preset) << ", finest scale ";
    if (search.finestScale < 0)
    {
      text << "of the preset";
    }
    else
    {
      text << search.finestScale;
    }
    text << ", gradient-descent iterations ";
    if (search.gradientDescentIterations == 0)
    {
      text << "of the preset)";
    }
    else
    {
      text << search.gradientDescentIterations << ")";
    }
  }
  return text.str();
}

namespace
{
/** A refiner that applies one refinement's parameters. */
class ParametersRefiner final : public FieldRefiner
{
public:
  explicit ParametersRefiner(FieldRefinementParameters parameters)
    : m_Parameters(std::move(parameters))
  {}
  torch::Tensor Refine(const ImageType * fixed, const ImageType * moving, const torch::Tensor & flow) const override
  {
    return RefineFlow(fixed, moving, flow, m_Parameters);
  }
  std::string Describe() const override { return uraft::Describe(m_Parameters); }
  bool GivesWayToFineUpdate() const override { return m_Parameters.method == FieldRefinement::Automatic; }

private:
  FieldRefinementParameters m_Parameters;
};
} // namespace

std::shared_ptr<const FieldRefiner>
CreateFieldRefiner(const FieldRefinementParameters & parameters)
{
  if (parameters.method == FieldRefinement::None)
  {
    return nullptr;
  }
  return std::make_shared<ParametersRefiner>(parameters);
}

} // namespace uraft
