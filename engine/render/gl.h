// The OpenGL 3.3 core API. The functions resolve to whichever library
// provides them at link time: OSMesa here (never libGL beside it, or every
// call goes to libGL and fails).
#pragma once

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
