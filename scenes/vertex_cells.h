// The impostor mappers (vtkOpenGLSphereMapper, vtkOpenGLStickMapper) draw a
// polydata's points only when it has cells: one vertex cell per point.
#pragma once

class vtkPolyData;

namespace caldem::scenes {

// Gives `poly` one vertex cell per point, for its n points (rebuilt only when n changed).
void set_vertex_cells(vtkPolyData* poly, long long n);

}  // namespace caldem::scenes
