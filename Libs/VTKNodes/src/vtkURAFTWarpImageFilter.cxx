#include "vtkURAFTWarpImageFilter.h"

#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkGeneralTransform.h>
#include <vtkGridTransform.h>
#include <vtkImageData.h>
#include <vtkImageReslice.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMatrix3x3.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkTransform.h>

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkURAFTWarpImageFilter);

namespace
{

vtkDataArray * FieldVectors(vtkImageData * field)
{
  vtkPointData * pd = field->GetPointData();
  vtkDataArray * array = pd->GetVectors();
  if (!array)
  {
    array = pd->GetScalars();
  }
  if (!array && pd->GetNumberOfArrays() > 0)
  {
    array = pd->GetArray(0);
  }
  return array;
}

bool IsIdentity(vtkMatrix3x3 * m)
{
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      if (std::abs(m->GetElement(i, j) - (i == j ? 1.0 : 0.0)) > 1e-12)
      {
        return false;
      }
    }
  }
  return true;
}

/** The affine map y -> O + D (y - O) from an image's index-aligned frame (direction ignored) to physical space. */
void IndexAlignedToPhysical(vtkImageData * image, vtkMatrix4x4 * out)
{
  vtkMatrix3x3 * d = image->GetDirectionMatrix();
  const double * o = image->GetOrigin();
  out->Identity();
  for (int i = 0; i < 3; ++i)
  {
    double translation = o[i];
    for (int j = 0; j < 3; ++j)
    {
      out->SetElement(i, j, d->GetElement(i, j));
      translation -= d->GetElement(i, j) * o[j];
    }
    out->SetElement(i, 3, translation);
  }
}

} // namespace

vtkURAFTWarpImageFilter::vtkURAFTWarpImageFilter()
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(1);
}

int vtkURAFTWarpImageFilter::FillInputPortInformation(int port, vtkInformation * info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  (void)port;
  return 1;
}

int vtkURAFTWarpImageFilter::RequestInformation(vtkInformation *, vtkInformationVector ** inputVector,
                                                vtkInformationVector * outputVector)
{
  vtkInformation * imageInfo = inputVector[0]->GetInformationObject(0);
  vtkInformation * fieldInfo = inputVector[1]->GetInformationObject(0);
  vtkInformation * outInfo = outputVector->GetInformationObject(0);
  if (!imageInfo || !fieldInfo)
  {
    vtkErrorMacro("both an image (port 0) and a displacement field (port 1) are needed");
    return 0;
  }
  // The output takes the field's grid.
  int extent[6];
  fieldInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  double spacing[3] = { 1.0, 1.0, 1.0 };
  double origin[3] = { 0.0, 0.0, 0.0 };
  double direction[9] = { 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0 };
  if (fieldInfo->Has(vtkDataObject::SPACING()))
  {
    fieldInfo->Get(vtkDataObject::SPACING(), spacing);
  }
  if (fieldInfo->Has(vtkDataObject::ORIGIN()))
  {
    fieldInfo->Get(vtkDataObject::ORIGIN(), origin);
  }
  if (fieldInfo->Has(vtkDataObject::DIRECTION()))
  {
    fieldInfo->Get(vtkDataObject::DIRECTION(), direction);
  }
  outInfo->Set(vtkDataObject::SPACING(), spacing, 3);
  outInfo->Set(vtkDataObject::ORIGIN(), origin, 3);
  outInfo->Set(vtkDataObject::DIRECTION(), direction, 9);

  int scalarType = VTK_FLOAT;
  int components = 1;
  if (vtkInformation * scalarInfo = vtkDataObject::GetActiveFieldInformation(
        imageInfo, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS))
  {
    scalarType = scalarInfo->Get(vtkDataObject::FIELD_ARRAY_TYPE());
    components = scalarInfo->Get(vtkDataObject::FIELD_NUMBER_OF_COMPONENTS());
  }
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, scalarType, components);
  return 1;
}

int vtkURAFTWarpImageFilter::RequestUpdateExtent(vtkInformation *, vtkInformationVector ** inputVector,
                                                 vtkInformationVector *)
{
  // The displacement can reach any input pixel, and the grid transform needs the whole field.
  for (int port = 0; port < 2; ++port)
  {
    vtkInformation * info = inputVector[port]->GetInformationObject(0);
    int extent[6];
    info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent);
    info->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), extent, 6);
  }
  return 1;
}

int vtkURAFTWarpImageFilter::RequestData(vtkInformation *, vtkInformationVector ** inputVector,
                                         vtkInformationVector * outputVector)
{
  vtkImageData * image = vtkImageData::GetData(inputVector[0]);
  vtkImageData * field = vtkImageData::GetData(inputVector[1]);
  vtkImageData * output = vtkImageData::GetData(outputVector);
  if (!image || !field || !output)
  {
    vtkErrorMacro("both an image (port 0) and a displacement field (port 1) are needed");
    return 0;
  }
  vtkDataArray * vectors = FieldVectors(field);
  if (!vectors || (vectors->GetNumberOfComponents() != 2 && vectors->GetNumberOfComponents() != 3))
  {
    vtkErrorMacro("the displacement field needs 2- or 3-component vectors");
    return 0;
  }
  if (vectors->GetNumberOfTuples() != field->GetNumberOfPoints())
  {
    vtkErrorMacro("the displacement field's vectors do not match its extent");
    return 0;
  }

  // The field along the grid's axes, D^T u, on the grid without its direction: vtkGridTransform's input.
  vtkMatrix3x3 * fieldDirection = field->GetDirectionMatrix();
  vtkNew<vtkImageData> grid;
  grid->SetExtent(field->GetExtent());
  grid->SetSpacing(field->GetSpacing());
  grid->SetOrigin(field->GetOrigin());
  vtkNew<vtkDoubleArray> displacement;
  displacement->SetNumberOfComponents(3);
  displacement->SetNumberOfTuples(vectors->GetNumberOfTuples());
  const int components = vectors->GetNumberOfComponents();
  for (vtkIdType i = 0; i < vectors->GetNumberOfTuples(); ++i)
  {
    double u[3] = { vectors->GetComponent(i, 0), vectors->GetComponent(i, 1),
                    components == 3 ? vectors->GetComponent(i, 2) : 0.0 };
    double aligned[3];
    for (int r = 0; r < 3; ++r)
    {
      aligned[r] = fieldDirection->GetElement(0, r) * u[0] + fieldDirection->GetElement(1, r) * u[1] +
                   fieldDirection->GetElement(2, r) * u[2];
    }
    displacement->SetTuple(i, aligned);
  }
  grid->GetPointData()->SetScalars(displacement);

  vtkNew<vtkGridTransform> gridTransform;
  gridTransform->SetDisplacementGridData(grid);
  gridTransform->SetInterpolationModeToLinear();
  gridTransform->SetDisplacementScale(1.0);
  gridTransform->SetDisplacementShift(0.0);

  // Output index-aligned frame -> (grid transform) -> physical -> input index-aligned frame.
  vtkNew<vtkGeneralTransform> transform;
  transform->PostMultiply();
  transform->Concatenate(gridTransform);
  const bool directions = !IsIdentity(fieldDirection) || !IsIdentity(image->GetDirectionMatrix());
  if (directions)
  {
    vtkNew<vtkMatrix4x4> toPhysical;
    IndexAlignedToPhysical(field, toPhysical);
    vtkNew<vtkMatrix4x4> inputToPhysical;
    IndexAlignedToPhysical(image, inputToPhysical);
    vtkNew<vtkMatrix4x4> fromPhysical;
    vtkMatrix4x4::Invert(inputToPhysical, fromPhysical);
    vtkNew<vtkTransform> first;
    first->SetMatrix(toPhysical);
    vtkNew<vtkTransform> second;
    second->SetMatrix(fromPhysical);
    transform->Concatenate(first);
    transform->Concatenate(second);
  }

  // vtkImageReslice of the input, its direction dropped (accounted for above).
  vtkNew<vtkImageData> input;
  input->ShallowCopy(image);
  input->SetDirectionMatrix(1, 0, 0, 0, 1, 0, 0, 0, 1);
  const int * inputExtent = image->GetExtent();
  const int * fieldExtent = field->GetExtent();
  if (inputExtent[4] == inputExtent[5] && fieldExtent[4] == fieldExtent[5])
  {
    // Two 2-D images (single slices, such as frames extracted from sequences at different z): warp in their
    // plane, the input's slice taken at the field's z.
    int extent[6];
    std::copy(inputExtent, inputExtent + 6, extent);
    extent[4] = extent[5] = fieldExtent[4];
    input->SetExtent(extent);
    double inputSpacing[3];
    double inputOrigin[3];
    image->GetSpacing(inputSpacing);
    image->GetOrigin(inputOrigin);
    inputSpacing[2] = field->GetSpacing()[2];
    inputOrigin[2] = field->GetOrigin()[2];
    input->SetSpacing(inputSpacing);
    input->SetOrigin(inputOrigin);
  }
  vtkNew<vtkImageReslice> reslice;
  reslice->SetInputData(input);
  reslice->SetResliceTransform(transform);
  reslice->SetOutputExtent(field->GetExtent());
  reslice->SetOutputSpacing(field->GetSpacing());
  reslice->SetOutputOrigin(field->GetOrigin());
  reslice->SetInterpolationMode(this->InterpolationMode == Nearest  ? VTK_RESLICE_NEAREST
                                : this->InterpolationMode == Cubic ? VTK_RESLICE_CUBIC
                                                                   : VTK_RESLICE_LINEAR);
  reslice->SetBackgroundLevel(this->BackgroundValue);
  reslice->BorderOn();
  reslice->SetOutputScalarType(image->GetScalarType());
  reslice->Update();

  output->ShallowCopy(reslice->GetOutput());
  output->SetDirectionMatrix(fieldDirection);
  if (vtkDataArray * scalars = output->GetPointData()->GetScalars())
  {
    if (vtkDataArray * inputScalars = image->GetPointData()->GetScalars(); inputScalars && inputScalars->GetName())
    {
      scalars->SetName(inputScalars->GetName());
    }
  }
  return 1;
}

void vtkURAFTWarpImageFilter::PrintSelf(ostream & os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "InterpolationMode: "
     << (this->InterpolationMode == Nearest ? "Nearest" : this->InterpolationMode == Cubic ? "Cubic" : "Linear") << "\n";
  os << indent << "BackgroundValue: " << this->BackgroundValue << "\n";
}
