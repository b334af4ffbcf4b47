#include <iostream>
int main() { std::cout << "afford\n"; }
