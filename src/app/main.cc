#include <cstdio>
int main() { std::puts("stonewalk: under construction"); return 0; }
