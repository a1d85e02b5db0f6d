// The built-in body's default no-fat lines (issue 17): where the skin is bound to the deeper
// layers and fat does not gather, so that sculpted fat forms pockets between them (seed 000
// Fig. 3): the linea alba (the abdomen's midline, from the pubic symphysis to the under-bust
// level), the inguinal folds (each from the anterior superior iliac spine to the pubic tubercle),
// and the inframammary folds (under each breast). Each line is a polyline on the skin, one point
// every `step` mm, found by marching forward from inside the trunk to the skin (the body's implicit
// surface), the bony ends from the pelvis laid on the body's landmarks (PelvisSkeleton.h).
#pragma once

#include "FatBrush.h"
#include "WomanBody.h"

namespace gravida
{

NoFatMarks defaultNoFatMarks(const WomanBody& body, double step = 5.0);

} // namespace gravida
