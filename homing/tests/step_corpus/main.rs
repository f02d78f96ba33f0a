//! STEP parts written by OpenCASCADE (`surfaces/tests/step/make_corpus.py`): every face imports
//! with its exact surface type, and the foot points on the trimmed faces agree with OCCT's exact
//! distances (`BRepExtrema_DistShapeShape`) at 600 points per part — to each face and to the
//! nearest face — around the part, beyond its edges and inside its holes and the material.

mod assembly;
mod edges;
mod parts;
mod real_cad;
mod reference;
mod seams;
mod sweeps;
