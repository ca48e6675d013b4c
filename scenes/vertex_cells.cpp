#include "scenes/vertex_cells.h"

#include <vtkCellArray.h>
#include <vtkIdTypeArray.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

namespace caldem::scenes {

void set_vertex_cells(vtkPolyData* poly, long long n) {
  vtkCellArray* verts = poly->GetVerts();
  if (verts && verts->GetNumberOfCells() == n) return;
  auto offsets = vtkSmartPointer<vtkIdTypeArray>::New();
  auto connectivity = vtkSmartPointer<vtkIdTypeArray>::New();
  offsets->SetNumberOfValues(n + 1);
  connectivity->SetNumberOfValues(n);
  for (vtkIdType k = 0; k < n; ++k) {
    offsets->SetValue(k, k);
    connectivity->SetValue(k, k);
  }
  offsets->SetValue(n, n);
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->SetData(offsets, connectivity);
  poly->SetVerts(cells);
}

}  // namespace caldem::scenes
